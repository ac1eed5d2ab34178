// libsdre_nlopt.so (solvers/plugin.hpp): the one place sdre touches NLopt. The NLopt half of
// solvers/nlopt_optimizer.hpp (the checks of the problem stay in nlopt_optimizer.cpp), behind the
// table of solvers/detail/plugin_api.hpp.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

#include "sdre/version.hpp"
#include "solvers/detail/plugin_api.hpp"
#include "solvers/nlopt_optimizer.hpp"

namespace sdre {

namespace {

// NLopt's enum for a name, or NLOPT_NUM_ALGORITHMS if it has none.
nlopt_algorithm algorithm_id(const std::string& name) {
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const char* spelled = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (spelled != nullptr && name == spelled) return static_cast<nlopt_algorithm>(a);
  }
  return NLOPT_NUM_ALGORITHMS;
}

std::string result_words(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval_reached";
    case nlopt::FTOL_REACHED:
      return "ftol_reached";
    case nlopt::XTOL_REACHED:
      return "xtol_reached";
    case nlopt::MAXEVAL_REACHED:
      return "maxeval_reached";
    case nlopt::MAXTIME_REACHED:
      return "maxtime_reached";
    case nlopt::ROUNDOFF_LIMITED:
      return "roundoff_limited";
    case nlopt::FORCED_STOP:
      return "forced_stop";
    default:
      return "failure";
  }
}

// What the C++ callbacks of NLopt see: the problem, the cache of the last point, the best point.
struct Session {
  const NloptProblem* problem = nullptr;
  const std::atomic<bool>* stop = nullptr;
  std::exception_ptr error;
  bool stopped = false;
  int evaluations = 0;
  int max_evaluations = 0;
  std::vector<double> last_x;
  double last_f = 0.0;
  Eigen::VectorXd last_c;
  bool has_best = false;
  Eigen::VectorXd best_x;
  double best_f = 0.0;
  double best_violation = 0.0;

  void evaluate(const std::vector<double>& x) {
    if (stop != nullptr && stop->load()) {
      stopped = true;
      throw nlopt::forced_stop();
    }
    // Some algorithms (DIRECT) may ask for a few points past maxeval; the budget is exact here.
    if (evaluations >= max_evaluations) throw nlopt::forced_stop();
    const Eigen::Map<const Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(x.size()));
    const Eigen::VectorXd point = xv;
    last_c.setZero(problem->constraints);
    double f = 0.0;
    try {
      f = problem->evaluate(point, last_c);
    } catch (...) {
      error = std::current_exception();
      throw nlopt::forced_stop();
    }
    ++evaluations;
    if (stop != nullptr && stop->load()) {
      stopped = true;  // the point may be incomplete: it is not a candidate
      throw nlopt::forced_stop();
    }
    last_x = x;
    last_f = f;
    const double violation = last_c.size() > 0 ? last_c.maxCoeff() : 0.0;
    const bool feasible = !(violation > 0.0);
    const bool best_feasible = has_best && !(best_violation > 0.0);
    bool better = !has_best;
    if (has_best) {
      if (feasible && best_feasible)
        better = f < best_f;
      else if (feasible != best_feasible)
        better = feasible;
      else
        better = violation < best_violation;
    }
    if (better) {
      has_best = true;
      best_x = point;
      best_f = f;
      best_violation = violation;
    }
  }

  bool cached(const double* x, unsigned n) const {
    return last_x.size() == n && std::memcmp(last_x.data(), x, n * sizeof(double)) == 0;
  }
};

// NOLINTNEXTLINE(readability-non-const-parameter): NLopt's nlopt_func takes a writable gradient
double objective_trampoline(unsigned n, const double* x, double* grad, void* data) {
  auto* s = static_cast<Session*>(data);
  (void)grad;  // derivative-free algorithms only
  std::vector<double> point(x, x + n);
  s->evaluate(point);
  return s->last_f;
}

// NOLINTNEXTLINE(readability-non-const-parameter): nlopt_mfunc takes a writable gradient
void constraints_trampoline(unsigned m, double* result, unsigned n, const double* x, double* grad,
                            void* data) {
  auto* s = static_cast<Session*>(data);
  (void)grad;
  if (!s->cached(x, n)) s->evaluate(std::vector<double>(x, x + n));
  for (unsigned i = 0; i < m; ++i) result[i] = s->last_c[static_cast<Eigen::Index>(i)];
}

std::vector<std::string> derivative_free_algorithms() {
  std::vector<std::string> names;
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const char* spelled = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (spelled == nullptr) continue;
    const std::string name = spelled;
    if (name.size() > 1 && name[1] == 'D') continue;  // GD_*, LD_*: need gradients
    names.push_back(name);
  }
  return names;
}

bool is_algorithm(const std::string& name) { return algorithm_id(name) != NLOPT_NUM_ALGORITHMS; }

NloptResult minimize(const NloptProblem& problem, const NloptSettings& settings,
                     const Eigen::VectorXd& x0, const std::atomic<bool>* stop, bool local) {
  const Eigen::Index n = problem.lower.size();
  const auto un = static_cast<unsigned>(n);
  nlopt::opt opt(static_cast<nlopt::algorithm>(algorithm_id(settings.algorithm)), un);
  const std::vector<double> lower(problem.lower.data(), problem.lower.data() + n);
  const std::vector<double> upper(problem.upper.data(), problem.upper.data() + n);
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_maxeval(settings.max_evaluations);
  if (settings.xtol_rel > 0.0) opt.set_xtol_rel(settings.xtol_rel);
  if (settings.ftol_rel > 0.0) opt.set_ftol_rel(settings.ftol_rel);
  if (settings.ftol_abs > 0.0) opt.set_ftol_abs(settings.ftol_abs);
  if (settings.population > 0) opt.set_population(static_cast<unsigned>(settings.population));
  if (settings.initial_step.size() == n) {
    opt.set_initial_step(
        std::vector<double>(settings.initial_step.data(), settings.initial_step.data() + n));
  }
  if (local) {
    nlopt::opt sub(static_cast<nlopt::algorithm>(algorithm_id(settings.local_algorithm)), un);
    if (settings.xtol_rel > 0.0) sub.set_xtol_rel(settings.xtol_rel);
    if (settings.ftol_rel > 0.0) sub.set_ftol_rel(settings.ftol_rel);
    if (settings.ftol_abs > 0.0) sub.set_ftol_abs(settings.ftol_abs);
    opt.set_local_optimizer(sub);
  }

  Session session;
  session.problem = &problem;
  session.stop = stop;
  session.max_evaluations = settings.max_evaluations;
  opt.set_min_objective(objective_trampoline, &session);
  if (problem.constraints > 0) {
    const std::vector<double> tol(static_cast<std::size_t>(problem.constraints),
                                  settings.constraint_tolerance);
    opt.add_inequality_mconstraint(constraints_trampoline, &session, tol);
  }

  nlopt::srand(settings.seed);
  std::vector<double> x(x0.data(), x0.data() + n);
  for (Eigen::Index i = 0; i < n; ++i) {
    x[static_cast<std::size_t>(i)] = std::clamp(x0[i], problem.lower[i], problem.upper[i]);
  }
  double f = 0.0;
  NloptResult result;
  try {
    result.status = result_words(opt.optimize(x, f));
  } catch (const nlopt::roundoff_limited&) {
    result.status = "roundoff_limited";
  } catch (const nlopt::forced_stop&) {
    result.status = session.stopped ? "forced_stop" : "maxeval_reached";
  } catch (const std::exception& e) {
    if (!session.error) {
      // NLopt's own failure (e.g. "nlopt failure" inside the algorithm): a status, the best
      // point seen is still valid.
      result.status = std::string("failure: ") + e.what();
    }
  }
  if (session.error) std::rethrow_exception(session.error);
  result.stopped = session.stopped;
  result.evaluations = session.evaluations;
  if (session.has_best) {
    result.x = session.best_x;
    result.f = session.best_f;
    result.max_constraint = session.best_violation;
  } else {
    result.x = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
    result.f = std::numeric_limits<double>::quiet_NaN();
  }
  return result;
}

const detail::NloptPlugin kTable{{detail::kPluginAbi, kVersion, kGitRevision},
                                 &derivative_free_algorithms,
                                 &is_algorithm,
                                 &minimize};

}  // namespace
}  // namespace sdre

extern "C" __attribute__((visibility("default"))) const void* sdre_nlopt_plugin() {
  return &sdre::kTable;
}
