#include "experiments/tuning_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/nst_curve.hpp"
#include "experiments/experiment_runner.hpp"
#include "experiments/json_io.hpp"
#include "experiments/yaml_reader.hpp"

namespace sdre {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// What the optimisers see of a failed evaluation: every g = 10 and J = 10 durations. Values that
// dominate every valid run (J twice the largest a valid run can have, g = 1000) were tried: on
// tune.yaml ISRES then found no feasible point with any of six seeds (nor with 2.5 times the
// budget), against the documented 3 with these (seed 1; experiments/nakayama2015/TUNING.md). The
// failure region borders the fast designs, and a cliff there keeps the search away. The reports and
// the local stages' starts rank failures last (better_evaluation).
constexpr double kFailedG = 10.0;
constexpr double kFailedDurations = 10.0;

std::string to_string(QGrouping g) {
  switch (g) {
    case QGrouping::kPerState:
      return "per-state";
    case QGrouping::kPerJoint:
      return "per-joint";
    case QGrouping::kShared:
      return "shared";
  }
  return "unknown";
}
std::string to_string(RGrouping g) { return g == RGrouping::kPerInput ? "per-input" : "shared"; }
std::string to_string(Aggregate a) { return a == Aggregate::kWorst ? "worst" : "mean"; }

template <class Enum>
Enum choice(const YamlValue& value, std::initializer_list<std::pair<const char*, Enum>> options) {
  const std::string name = value.as_string();
  std::string list;
  for (const auto& [spelling, e] : options) {
    if (name == spelling) return e;
    list += (list.empty() ? "'" : ", '") + std::string(spelling) + "'";
  }
  value.fail("one of " + list);
}

std::pair<double, double> interval(const YamlValue& v) {
  const std::vector<double> b = v.as_vector();
  if (b.size() != 2 || !(b[0] < b[1])) v.fail("[lower, upper] with lower < upper");
  return {b[0], b[1]};
}

Eigen::VectorXd angles_deg(const YamlValue& v, Eigen::Index n, double unit) {
  const std::vector<double> a = v.as_vector();
  if (static_cast<Eigen::Index>(a.size()) != n) {
    v.fail("a list of " + std::to_string(n) + " numbers (one per joint)");
  }
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n) * unit;
}

// Groups of state (Q) and input (R) indices sharing one weight.
std::vector<std::vector<int>> q_groups(const TuningStudyConfig& s) {
  const int n = static_cast<int>(s.experiment.scenario.q_target.size());
  std::vector<std::vector<int>> g;
  switch (s.q_grouping) {
    case QGrouping::kPerState:
      for (int i = 0; i < 2 * n; ++i) g.push_back({i});
      break;
    case QGrouping::kPerJoint:
      for (int j = 0; j < n; ++j) g.push_back({j, n + j});
      break;
    case QGrouping::kShared: {
      std::vector<int> all;
      all.reserve(2 * static_cast<std::size_t>(n));
      for (int i = 0; i < 2 * n; ++i) all.push_back(i);
      g.push_back(all);
    } break;
  }
  return g;
}

std::vector<std::vector<int>> r_groups(const TuningStudyConfig& s) {
  const int m = static_cast<int>(s.baseline.R.rows());
  std::vector<std::vector<int>> g;
  if (s.r_grouping == RGrouping::kPerInput) {
    for (int i = 0; i < m; ++i) g.push_back({i});
  } else {
    std::vector<int> all;
    all.reserve(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) all.push_back(i);
    g.push_back(all);
  }
  return g;
}

double group_log10(const Eigen::VectorXd& diagonal, const std::vector<int>& group) {
  double sum = 0.0;
  for (int i : group) sum += std::log10(diagonal[i]);
  return sum / static_cast<double>(group.size());
}

std::string number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::string yaml_list(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number(v[i]);
  return s + "]";
}

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

double TuningEvaluation::violation() const {
  double v = 0.0;
  for (const auto& c : constraints) v = std::max(v, c.g);
  return v;
}

// ------------------------------------------------------------------------------------------
// Loading
// ------------------------------------------------------------------------------------------

TuningStudyConfig load_tuning_study(const std::string& path) {
  const YamlValue root = load_yaml_file(path);
  root.allow_only({"experiment", "controller", "scenario", "plant", "initial_states", "aggregate",
                   "weights", "objective", "constraints", "stages", "threads"});
  TuningStudyConfig s;
  s.path = path;
  const YamlValue experiment_value = root.required("experiment");
  const std::string experiment_path =
      (std::filesystem::path(path).parent_path() / experiment_value.as_string())
          .lexically_normal()
          .string();
  try {
    s.experiment = load_experiment_file(experiment_path);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(experiment_value.where() + ": in the experiment file: " + e.what());
  }
  ExperimentConfig& ex = s.experiment;
  const auto n = ex.scenario.q_target.size();

  if (const auto v = root.optional("controller")) {
    const std::string name = v->as_string();
    const auto it = std::find_if(ex.controllers.begin(), ex.controllers.end(),
                                 [&](const ControllerConfig& c) { return c.name == name; });
    if (it == ex.controllers.end()) v->fail("the name of a controller of the experiment");
    s.baseline = *it;
  } else {
    s.baseline = ex.controllers.front();
  }
  if (!s.baseline.Q.isDiagonal(0.0) || !s.baseline.R.isDiagonal(0.0) ||
      !(s.baseline.Q.diagonal().array() > 0.0).all()) {
    throw std::invalid_argument(experiment_value.where() + ": the baseline controller '" +
                                s.baseline.name +
                                "' must have diagonal weights with Q_ii > 0 (the study works in "
                                "log10 of the diagonal)");
  }
  ex.controllers = {s.baseline};

  if (const auto sc = root.optional("scenario")) {
    sc->allow_only({"duration", "settling_band"});
    if (const auto v = sc->optional("duration")) {
      ex.scenario.duration = v->as_positive();
      if (ex.scenario.duration < ex.scenario.sample_time) {
        v->fail("a duration of at least one sample time");
      }
      if (!whole_number_of_samples(ex.scenario.duration, ex.scenario.sample_time)) {
        v->fail("a whole number of the experiment's sample times");
      }
    }
    if (const auto v = sc->optional("settling_band")) {
      ex.scenario.settling_band = v->as_positive();
      if (ex.scenario.settling_band >= 1.0) v->fail("a fraction in (0, 1)");
    }
  }
  if (const auto p = root.optional("plant")) {
    p->allow_only({"rtol", "atol", "max_steps"});
    if (const auto v = p->optional("rtol")) {
      ex.plant.integrator.rtol = v->as_positive();
      if (ex.plant.integrator.rtol >= 1.0) v->fail("a relative tolerance in (0, 1)");
    }
    if (const auto v = p->optional("atol")) ex.plant.integrator.atol = v->as_positive();
    if (const auto v = p->optional("max_steps")) {
      ex.plant.integrator.max_steps = v->as_whole_number(1, 1'000'000'000);
    }
  }

  s.initial_states.push_back({ex.scenario.q_initial, ex.scenario.qdot_initial});
  if (const auto list = root.optional("initial_states")) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      const YamlValue st = (*list)[i];
      st.allow_only({"q_initial_deg", "qdot_initial_deg_s"});
      InitialState state{angles_deg(st.required("q_initial_deg"), n, kDeg),
                         ex.scenario.qdot_initial};
      if (const auto v = st.optional("qdot_initial_deg_s")) state.qdot = angles_deg(*v, n, kDeg);
      s.initial_states.push_back(state);
    }
  }
  for (std::size_t i = 0; i < s.initial_states.size(); ++i) {
    if ((s.initial_states[i].q - ex.scenario.q_target).cwiseAbs().maxCoeff() == 0.0) {
      throw std::invalid_argument(root.where() + ": initial state " + std::to_string(i) +
                                  " is the target itself: the settling band would be empty");
    }
  }

  if (const auto v = root.optional("aggregate")) {
    s.aggregate = choice<Aggregate>(*v, {{"worst", Aggregate::kWorst}, {"mean", Aggregate::kMean}});
  }

  const YamlValue w = root.required("weights");
  w.allow_only({"Q", "R", "Q_log10", "R_log10"});
  if (const auto v = w.optional("Q")) {
    s.q_grouping = choice<QGrouping>(*v, {{"per-state", QGrouping::kPerState},
                                          {"per-joint", QGrouping::kPerJoint},
                                          {"shared", QGrouping::kShared}});
  }
  if (const auto v = w.optional("R")) {
    s.r_grouping = choice<RGrouping>(
        *v, {{"per-input", RGrouping::kPerInput}, {"shared", RGrouping::kShared}});
  }
  // One decision variable a Q group: the baseline must be a point of that space, or the study's
  // "baseline" (its weights' log-mean in each group) would be another controller than the one
  // that best.yaml and the verification run.
  for (const auto& group : q_groups(s)) {
    for (int i : group) {
      if (s.baseline.Q(i, i) == s.baseline.Q(group[0], group[0])) continue;
      const auto q = w.optional("Q");
      throw std::invalid_argument(
          (q ? q->where() : w.where()) + ": the baseline controller '" + s.baseline.name +
          "' has different Q weights within one group of this grouping (Q_" +
          std::to_string(group[0] + 1) + " = " + number(s.baseline.Q(group[0], group[0])) + ", Q_" +
          std::to_string(i + 1) + " = " + number(s.baseline.Q(i, i)) +
          "), so it is not a point of the study's weights; use Q: per-state, or give the "
          "baseline one weight per group");
    }
  }
  std::tie(s.q_log10_min, s.q_log10_max) = interval(w.required("Q_log10"));
  if (const auto v = w.optional("R_log10")) {
    std::tie(s.r_log10_min, s.r_log10_max) = interval(*v);
  } else if (s.r_grouping == RGrouping::kPerInput) {
    w.required("R_log10");  // free R variables need bounds
  }

  if (const auto o = root.optional("objective")) {
    o->allow_only({"itae_weight", "penalty_weight", "divergence_factor"});
    if (const auto v = o->optional("itae_weight")) {
      s.itae_weight = v->as_double();
      if (s.itae_weight < 0.0) v->fail("a weight ≥ 0");
    }
    if (const auto v = o->optional("penalty_weight")) s.penalty_weight = v->as_positive();
    if (const auto v = o->optional("divergence_factor")) {
      s.divergence_factor = v->as_positive();
      if (s.divergence_factor <= 1.0) v->fail("a factor > 1");
    }
  }

  if (const auto c = root.optional("constraints")) {
    c->allow_only(
        {"from_time_s", "min_tension_N", "peak_tension_N", "motor_angle_deg", "elongation_in_fit"});
    if (const auto v = c->optional("from_time_s")) {
      s.constraints_from_s = v->as_double();
      if (s.constraints_from_s < 0.0 || s.constraints_from_s >= ex.scenario.duration) {
        v->fail("a time in [0, duration)");
      }
    }
    if (const auto v = c->optional("min_tension_N")) {
      const double limit = v->as_positive();
      const auto& nst = ex.arm.parameters.nst;
      double elongation = 0.0;
      try {
        elongation = NstCurve(nst).elongation_for_tension(limit);
      } catch (const std::invalid_argument& e) {
        v->fail(std::string("a tension the NST reaches inside its fitted range (") + e.what() +
                ")");
      }
      s.constraints.push_back(
          {"min_tension_N", limit, true, nst.fit_max - nst.fit_min, elongation});
    }
    if (const auto v = c->optional("peak_tension_N")) {
      const double limit = v->as_positive();
      s.constraints.push_back({"peak_tension_N", limit, false, limit});
    }
    if (const auto v = c->optional("motor_angle_deg")) {
      const auto [lo, hi] = interval(*v);
      s.constraints.push_back({"min_motor_angle_deg", lo, true, hi - lo});
      s.constraints.push_back({"max_motor_angle_deg", hi, false, hi - lo});
    }
    if (const auto v = c->optional("elongation_in_fit"); v && v->as_bool()) {
      const auto& nst = ex.arm.parameters.nst;
      const double width = nst.fit_max - nst.fit_min;
      s.constraints.push_back({"min_elongation_m", nst.fit_min, true, width});
      s.constraints.push_back({"max_elongation_m", nst.fit_max, false, width});
    }
  }

  const YamlValue stages = root.required("stages");
  if (stages.size() == 0) stages.fail("a non-empty list of stages");
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const YamlValue st = stages[i];
    st.allow_only({"algorithm", "local_algorithm", "max_evaluations", "starts", "xtol_rel",
                   "ftol_rel", "ftol_abs", "population", "seed", "initial_step"});
    TuningStage stage;
    const YamlValue algorithm = st.required("algorithm");
    stage.nlopt.algorithm = algorithm.as_string();
    try {
      nlopt_check_algorithm(stage.nlopt.algorithm);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(algorithm.where() + ": " + e.what());
    }
    if (const auto v = st.optional("local_algorithm")) {
      stage.nlopt.local_algorithm = v->as_string();
      try {
        nlopt_check_algorithm(stage.nlopt.local_algorithm);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(v->where() + ": " + e.what());
      }
    } else if (stage.nlopt.algorithm.rfind("AUGLAG", 0) == 0) {
      st.required("local_algorithm");
    }
    const YamlValue budget = st.required("max_evaluations");
    const double b = budget.as_positive();
    if (b != std::floor(b) || b > 1e7) budget.fail("a whole number of evaluations ≤ 1e7");
    stage.nlopt.max_evaluations = static_cast<int>(b);
    if (const auto v = st.optional("starts")) {
      const double k = v->as_positive();
      if (k != std::floor(k) || k > 1024) v->fail("a whole number of starts in 1..1024");
      stage.starts = static_cast<int>(k);
    }
    auto nonnegative = [](const YamlValue& v) {
      const double x = v.as_double();
      if (x < 0.0) v.fail("a number ≥ 0");
      return x;
    };
    if (const auto v = st.optional("xtol_rel")) stage.nlopt.xtol_rel = nonnegative(*v);
    if (const auto v = st.optional("ftol_rel")) stage.nlopt.ftol_rel = nonnegative(*v);
    if (const auto v = st.optional("ftol_abs")) stage.nlopt.ftol_abs = nonnegative(*v);
    if (const auto v = st.optional("population")) {
      stage.nlopt.population = static_cast<int>(v->as_whole_number(0, 1'000'000));
    }
    if (const auto v = st.optional("seed")) {
      const double seed = nonnegative(*v);
      if (seed != std::floor(seed) || seed > 4294967295.0) v->fail("a whole number seed < 2^32");
      stage.nlopt.seed = static_cast<unsigned long>(seed);
    }
    if (const auto v = st.optional("initial_step")) {
      stage.nlopt.initial_step = Eigen::VectorXd::Constant(1, v->as_positive());  // sized later
    }
    if (stage.starts > 1 && nlopt_is_global(stage.nlopt.algorithm) &&
        !nlopt_is_stochastic(stage.nlopt.algorithm)) {
      st.required("starts").fail("1 start: " + stage.nlopt.algorithm +
                                 " is deterministic and ignores the start point, so more starts "
                                 "would repeat the same run");
    }
    if (nlopt_is_stochastic(stage.nlopt.algorithm) && !st.has("seed")) {
      st.required("seed");  // a stochastic stage is reproducible only with its seed given
    }
    s.stages.push_back(stage);
  }
  const int dim = decision_size(s);
  for (auto& stage : s.stages) {
    if (stage.nlopt.initial_step.size() == 1) {
      stage.nlopt.initial_step = Eigen::VectorXd::Constant(dim, stage.nlopt.initial_step[0]);
    }
  }
  if (const auto v = root.optional("threads")) {
    const double t = v->as_double();
    if (t < 0.0 || t != std::floor(t) || t > 1024) v->fail("a whole number of threads, 0 = all");
    s.threads = static_cast<int>(t);
  }

  nlohmann::json constraints = nlohmann::json::object();
  for (const auto& c : s.constraints) {
    constraints[c.name] = {
        {"limit", c.limit}, {"sense", c.lower ? ">=" : "<="}, {"scale", c.scale}};
    if (c.name == "min_tension_N") constraints[c.name]["elongation_m"] = c.elongation;
  }
  nlohmann::json stages_json = nlohmann::json::array();
  for (const auto& st : s.stages) {
    stages_json.push_back(
        {{"algorithm", st.nlopt.algorithm},
         {"local_algorithm", st.nlopt.local_algorithm},
         {"max_evaluations", st.nlopt.max_evaluations},
         {"starts", st.starts},
         {"xtol_rel", st.nlopt.xtol_rel},
         {"ftol_rel", st.nlopt.ftol_rel},
         {"ftol_abs", st.nlopt.ftol_abs},
         {"population", st.nlopt.population},
         {"seed", st.nlopt.seed},
         {"constraints", nlopt_supports_constraints(st.nlopt.algorithm) ? "nlopt" : "penalty"}});
  }
  nlohmann::json states = nlohmann::json::array();
  for (const auto& st : s.initial_states) {
    states.push_back({{"q_initial_deg", vector_to_json(st.q / kDeg)},
                      {"qdot_initial_deg_s", vector_to_json(st.qdot / kDeg)}});
  }
  s.resolved = {
      {"file", path},
      {"experiment", ex.resolved},
      {"controller", s.baseline.name},
      {"duration", ex.scenario.duration},
      {"settling_band", ex.scenario.settling_band},
      {"integrator",
       {{"rtol", ex.plant.integrator.rtol},
        {"atol", ex.plant.integrator.atol},
        {"max_steps", ex.plant.integrator.max_steps}}},
      {"initial_states", states},
      {"aggregate", to_string(s.aggregate)},
      {"weights",
       {{"Q", to_string(s.q_grouping)},
        {"R", to_string(s.r_grouping)},
        {"Q_log10", {s.q_log10_min, s.q_log10_max}},
        {"R_log10", {s.r_log10_min, s.r_log10_max}},
        {"fixed", "the first R group, at the baseline value " + number(s.baseline.R(0, 0)) +
                      " (scaling Q and R together "
                      "leaves the gain unchanged)"},
        {"variables", dim}}},
      {"objective",
       {{"itae_weight", s.itae_weight},
        {"penalty_weight", s.penalty_weight},
        {"divergence_factor", s.divergence_factor}}},
      {"constraints", {{"from_time_s", s.constraints_from_s}, {"limits", constraints}}},
      {"stages", stages_json},
      {"threads", s.threads}};
  return s;
}

// ------------------------------------------------------------------------------------------
// Decision space
// ------------------------------------------------------------------------------------------

int decision_size(const TuningStudyConfig& s) {
  return static_cast<int>(q_groups(s).size() + r_groups(s).size()) - 1;
}

Eigen::VectorXd decision_lower(const TuningStudyConfig& s) {
  const auto nq = static_cast<Eigen::Index>(q_groups(s).size());
  Eigen::VectorXd lo(decision_size(s));
  lo.head(nq).setConstant(s.q_log10_min);
  lo.tail(lo.size() - nq).setConstant(s.r_log10_min);
  return lo;
}

Eigen::VectorXd decision_upper(const TuningStudyConfig& s) {
  const auto nq = static_cast<Eigen::Index>(q_groups(s).size());
  Eigen::VectorXd hi(decision_size(s));
  hi.head(nq).setConstant(s.q_log10_max);
  hi.tail(hi.size() - nq).setConstant(s.r_log10_max);
  return hi;
}

Eigen::VectorXd baseline_point(const TuningStudyConfig& s) {
  const auto qg = q_groups(s);
  const auto rg = r_groups(s);
  Eigen::VectorXd x(decision_size(s));
  const Eigen::VectorXd q = s.baseline.Q.diagonal();
  const Eigen::VectorXd r = s.baseline.R.diagonal();
  Eigen::Index k = 0;
  for (const auto& g : qg) x[k++] = group_log10(q, g);
  for (std::size_t i = 1; i < rg.size(); ++i) x[k++] = group_log10(r, rg[i]);
  return x;
}

ControllerConfig controller_at(const TuningStudyConfig& s, const Eigen::VectorXd& x) {
  const auto qg = q_groups(s);
  const auto rg = r_groups(s);
  if (x.size() != decision_size(s)) {
    throw std::invalid_argument("controller_at: x has size " + std::to_string(x.size()) +
                                ", the study has " + std::to_string(decision_size(s)));
  }
  ControllerConfig c = s.baseline;
  Eigen::VectorXd q(c.Q.rows()), r = c.R.diagonal();
  Eigen::Index k = 0;
  for (const auto& g : qg) {
    const double w = std::pow(10.0, x[k++]);
    for (int i : g) q[i] = w;
  }
  // The first R group keeps the baseline's weights (the fixed scale).
  for (std::size_t gi = 1; gi < rg.size(); ++gi) {
    const double w = std::pow(10.0, x[k++]);
    for (int i : rg[gi]) r[i] = w;
  }
  c.Q = q.asDiagonal();
  c.R = r.asDiagonal();
  return c;
}

// ------------------------------------------------------------------------------------------
// One evaluation
// ------------------------------------------------------------------------------------------

double smooth_settling_time(const Trajectory& trajectory, double band_fraction, double duration) {
  const auto& samples = trajectory.samples;
  if (samples.empty()) return std::numeric_limits<double>::infinity();
  const int n = trajectory.joints;
  auto peak = [&](std::size_t k) { return samples[k].x.head(n).cwiseAbs().maxCoeff(); };
  const double band = band_fraction * peak(0);
  for (std::size_t k = samples.size(); k-- > 0;) {
    const double mk = peak(k);
    if (mk > band) {
      if (k + 1 == samples.size()) return duration * mk / band;
      const double mk1 = peak(k + 1);
      return samples[k].t + (samples[k + 1].t - samples[k].t) * (mk - band) / (mk - mk1);
    }
  }
  return samples.front().t;
}

std::vector<ConstraintValue> evaluate_constraints(const TuningStudyConfig& s,
                                                  const Trajectory& trajectory) {
  double min_tension = std::numeric_limits<double>::infinity();
  double max_tension = -min_tension, min_u = min_tension, max_u = -min_tension;
  double min_l = min_tension, max_l = -min_tension;
  bool any = false;
  for (const TrajectorySampleView& sample : trajectory.samples) {
    if (sample.t < s.constraints_from_s - 1e-12) continue;
    any = true;
    min_tension = std::min(min_tension, sample.tension.minCoeff());
    max_tension = std::max(max_tension, sample.tension.maxCoeff());
    min_u = std::min(min_u, sample.u.minCoeff() / kDeg);
    max_u = std::max(max_u, sample.u.maxCoeff() / kDeg);
    min_l = std::min(min_l, sample.elongation.minCoeff());
    max_l = std::max(max_l, sample.elongation.maxCoeff());
  }
  std::vector<ConstraintValue> out;
  for (const TuningConstraint& c : s.constraints) {
    ConstraintValue v;
    v.name = c.name;
    v.limit = c.limit;
    if (any) {
      double value = 0.0;
      if (c.name == "min_tension_N")
        value = min_tension;
      else if (c.name == "peak_tension_N")
        value = max_tension;
      else if (c.name == "min_motor_angle_deg")
        value = min_u;
      else if (c.name == "max_motor_angle_deg")
        value = max_u;
      else if (c.name == "min_elongation_m")
        value = min_l;
      else if (c.name == "max_elongation_m")
        value = max_l;
      v.value = value;
      v.g = c.name == "min_tension_N" ? (c.elongation - min_l) / c.scale
                                      : (c.lower ? c.limit - value : value - c.limit) / c.scale;
      if (!std::isfinite(v.g)) v.g = kFailedG;
    } else {
      v.g = kFailedG;
    }
    out.push_back(v);
  }
  return out;
}

struct TuningEvaluator::Impl {
  const TuningStudyConfig& study;
  ExperimentSetup setup;
  std::vector<ExperimentConfig> configs;  // one per initial state
  explicit Impl(const TuningStudyConfig& s) : study(s), setup(make_experiment_setup(s.experiment)) {
    for (const InitialState& st : s.initial_states) {
      ExperimentConfig c = s.experiment;
      c.scenario.q_initial = st.q;
      c.scenario.qdot_initial = st.qdot;
      configs.push_back(std::move(c));
    }
  }

  StateOutcome run_state(std::size_t i, const ControllerConfig& controller,
                         const std::atomic<bool>* stop, bool& interrupted) const {
    const ExperimentConfig& config = configs[i];
    const ScenarioConfig& sc = config.scenario;
    const int nj = static_cast<int>(sc.q_target.size());
    const double e0 = (sc.q_initial - sc.q_target).cwiseAbs().maxCoeff();
    const double limit = study.divergence_factor * e0;
    RunOptions options;
    options.stop = stop;
    options.check = [&](const TrajectorySample& sample) -> std::string {
      const double e = sample.x.head(nj).cwiseAbs().maxCoeff();
      if (!sample.x.allFinite() || !(e <= limit)) {
        return "diverged: |dq| = " + number(e / kDeg) + " deg at t = " + number(sample.t) +
               " s, beyond " + number(study.divergence_factor) + " x the initial error";
      }
      return {};
    };
    const ControllerRun run = run_controller(config, setup, controller, options);
    StateOutcome out;
    out.settling_time_s = run.metrics.settling_time_s;
    out.itae = run.metrics.itae;
    out.peak_tension_N = run.metrics.peak_tension_N;
    out.smooth_settling_s = smooth_settling_time(run.trajectory, sc.settling_band, sc.duration);
    out.constraints = evaluate_constraints(study, run.trajectory);
    if (run.status == RunStatus::kInterrupted) {
      interrupted = true;
      out.reason = run.reason;
    } else if (run.status == RunStatus::kFailed) {
      out.reason = run.reason;
    } else if (run.solver.fallbacks > 0) {
      out.reason = "the SDRE could not be solved at " + std::to_string(run.solver.fallbacks) +
                   " samples (first: " + run.first_fallback + ")";
    } else {
      out.ok = true;
    }
    if (!out.ok) {
      for (auto& c : out.constraints) c.g = kFailedG;
    }
    return out;
  }
};

TuningEvaluator::TuningEvaluator(const TuningStudyConfig& study)
    : impl_(std::make_unique<Impl>(study)) {}
TuningEvaluator::~TuningEvaluator() = default;

TuningEvaluation TuningEvaluator::evaluate(const Eigen::VectorXd& x, int threads,
                                           const std::atomic<bool>* stop) const {
  const TuningStudyConfig& s = impl_->study;
  TuningEvaluation e;
  e.x = x;
  const ControllerConfig controller = controller_at(s, x);
  e.q = controller.Q.diagonal();
  e.r = controller.R.diagonal();
  const std::size_t count = s.initial_states.size();
  e.states.resize(count);
  std::vector<char> interrupted(count, 0);
  std::vector<std::exception_ptr> errors(count);
  auto work = [&](std::size_t first, std::size_t stride) {
    for (std::size_t i = first; i < count; i += stride) {
      try {
        bool stopped = false;
        e.states[i] = impl_->run_state(i, controller, stop, stopped);
        interrupted[i] = stopped;
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const auto workers =
      static_cast<std::size_t>(std::clamp<long>(threads, 1, static_cast<long>(count)));
  if (workers <= 1) {
    work(0, 1);
  } else {
    std::vector<std::thread> pool;
    for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work, w, workers);
    work(0, workers);
    for (auto& t : pool) t.join();
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (errors[i]) {
      // An input error or a bug inside a run (not a numerical outcome): a failed point.
      try {
        std::rethrow_exception(errors[i]);
      } catch (const std::exception& ex) {
        e.states[i] = StateOutcome{};
        e.states[i].reason = std::string("error: ") + ex.what();
        e.states[i].constraints = evaluate_constraints(s, Trajectory{});
      }
    }
    if (interrupted[i]) e.interrupted = true;
  }

  double worst_j = -std::numeric_limits<double>::infinity(), sum_j = 0.0;
  double worst_t = 0.0, sum_t = 0.0;
  bool settled = true;
  for (std::size_t i = 0; i < count; ++i) {
    const StateOutcome& st = e.states[i];
    if (!st.ok && !e.failed) {
      e.failed = true;
      e.reason =
          (count > 1 ? "initial state " + std::to_string(i) + ": " : std::string()) + st.reason;
    }
    const double j = st.smooth_settling_s + s.itae_weight * st.itae;
    worst_j = std::max(worst_j, j);
    sum_j += j;
    if (st.settling_time_s) {
      worst_t = std::max(worst_t, *st.settling_time_s);
      sum_t += *st.settling_time_s;
    } else {
      settled = false;
    }
    e.peak_tension_N = std::max(e.peak_tension_N, st.peak_tension_N);
  }
  const bool worst = s.aggregate == Aggregate::kWorst;
  e.objective = worst ? worst_j : sum_j / static_cast<double>(count);
  if (settled && !e.failed)
    e.settling_time_s = worst ? worst_t : sum_t / static_cast<double>(count);
  e.constraints = e.states[0].constraints;
  for (std::size_t i = 1; i < count; ++i) {
    for (std::size_t c = 0; c < e.constraints.size(); ++c) {
      if (e.states[i].constraints[c].g > e.constraints[c].g) {
        e.constraints[c] = e.states[i].constraints[c];
      }
    }
  }
  if (e.failed || !std::isfinite(e.objective)) {
    e.failed = true;
    if (e.reason.empty()) e.reason = "the objective is not finite";
    e.objective = kFailedDurations * s.experiment.scenario.duration;
    e.settling_time_s.reset();
    for (auto& c : e.constraints) c.g = kFailedG;
  }
  e.feasible = !e.failed && e.violation() <= 0.0;
  e.seen = e.objective;
  return e;
}

// ------------------------------------------------------------------------------------------
// The study
// ------------------------------------------------------------------------------------------

bool less_violating(const TuningEvaluation& a, const TuningEvaluation& b) {
  if (a.failed != b.failed) return !a.failed;
  if (a.violation() != b.violation()) return a.violation() < b.violation();
  return a.objective < b.objective;
}

bool better_evaluation(const TuningEvaluation& a, std::size_t ia, const TuningEvaluation& b,
                       std::size_t ib) {
  if (a.failed != b.failed) return !a.failed;
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) {
    const double ta = a.settling_time_s.value_or(std::numeric_limits<double>::infinity());
    const double tb = b.settling_time_s.value_or(std::numeric_limits<double>::infinity());
    if (ta != tb) return ta < tb;
  } else if (a.violation() != b.violation()) {
    return a.violation() < b.violation();
  }
  if (a.objective != b.objective) return a.objective < b.objective;
  return ia < ib;
}

namespace {

// The k best distinct points of the history (by better_evaluation).
std::vector<Eigen::VectorXd> best_points(const std::vector<TuningEvaluation>& history, int k) {
  std::vector<std::size_t> order(history.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return better_evaluation(history[a], a, history[b], b);
  });
  std::vector<Eigen::VectorXd> points;
  for (std::size_t i : order) {
    if (static_cast<int>(points.size()) == k) break;
    const Eigen::VectorXd& x = history[i].x;
    const bool seen =
        std::any_of(points.begin(), points.end(), [&](const Eigen::VectorXd& p) { return p == x; });
    if (!seen) points.push_back(x);
  }
  while (static_cast<int>(points.size()) < k) points.push_back(points.front());
  return points;
}

struct StartResult {
  std::vector<TuningEvaluation> history;
  StageRun run;
  std::exception_ptr error;
};

}  // namespace

TuningResult run_tuning_study(const TuningStudyConfig& s, const TuningOptions& options) {
  const auto start_time = std::chrono::steady_clock::now();
  TuningResult result;
  int threads = options.threads > 0 ? options.threads : s.threads;
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  result.threads = threads;
  const TuningEvaluator evaluator(s);
  const Eigen::VectorXd lower = decision_lower(s), upper = decision_upper(s);

  TuningEvaluation baseline = evaluator.evaluate(baseline_point(s), threads, options.stop);
  baseline.stage = "baseline";
  if (baseline.interrupted) {
    result.status = "interrupted";
    return result;
  }
  result.history.push_back(std::move(baseline));

  for (std::size_t si = 0; si < s.stages.size() && result.status == "complete"; ++si) {
    const TuningStage& stage = s.stages[si];
    const std::string name = std::to_string(si) + ":" + stage.nlopt.algorithm;
    const bool constrained = nlopt_supports_constraints(stage.nlopt.algorithm);
    const bool global = nlopt_is_global(stage.nlopt.algorithm);
    const std::vector<Eigen::VectorXd> starts =
        global ? std::vector<Eigen::VectorXd>(stage.starts, best_points(result.history, 1)[0])
               : best_points(result.history, stage.starts);
    const int concurrent = std::min(stage.starts, threads);
    const int inner = std::max(1, threads / concurrent);
    std::vector<StartResult> outcomes(static_cast<std::size_t>(stage.starts));

    auto run_start = [&](int k) {
      StartResult& out = outcomes[static_cast<std::size_t>(k)];
      NloptSettings settings = stage.nlopt;
      settings.seed = stage.nlopt.seed + static_cast<unsigned long>(k);
      out.run = {name, k, stage.nlopt.algorithm, settings.seed, "", 0};
      NloptProblem problem;
      problem.lower = lower;
      problem.upper = upper;
      problem.constraints = constrained ? static_cast<int>(s.constraints.size()) : 0;
      problem.evaluate = [&](const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> c) {
        TuningEvaluation e = evaluator.evaluate(x, inner, options.stop);
        e.stage = name;
        e.start = k;
        double seen = e.objective;
        if (constrained) {
          for (std::size_t i = 0; i < e.constraints.size(); ++i) {
            c[static_cast<Eigen::Index>(i)] = e.constraints[i].g;
          }
        } else {
          for (const auto& g : e.constraints) seen += s.penalty_weight * std::max(0.0, g.g);
        }
        e.seen = seen;
        if (!e.interrupted) out.history.push_back(std::move(e));
        return seen;
      };
      try {
        const NloptResult r =
            nlopt_minimize(problem, settings, starts[static_cast<std::size_t>(k)], options.stop);
        out.run.status = r.status;
        out.run.evaluations = r.evaluations;
      } catch (...) {
        out.error = std::current_exception();
      }
    };
    if (concurrent <= 1) {
      for (int k = 0; k < stage.starts; ++k) run_start(k);
    } else {
      std::vector<std::thread> pool;
      pool.reserve(static_cast<std::size_t>(concurrent));
      for (int w = 0; w < concurrent; ++w) {
        pool.emplace_back([&, w] {
          for (int k = w; k < stage.starts; k += concurrent) run_start(k);
        });
      }
      for (auto& t : pool) t.join();
    }
    for (StartResult& out : outcomes) {
      if (out.error) std::rethrow_exception(out.error);
      for (auto& e : out.history) result.history.push_back(std::move(e));
      result.runs.push_back(out.run);
    }
    if (options.stop != nullptr && options.stop->load()) result.status = "interrupted";
    if (options.progress) {
      std::fprintf(stderr, "  stage %s: %zu evaluations so far\n", name.c_str(),
                   result.history.size());
    }
  }

  for (std::size_t i = 0; i < result.history.size(); ++i) {
    const TuningEvaluation& e = result.history[i];
    if (e.feasible &&
        (!result.best || better_evaluation(e, i, result.history[*result.best], *result.best))) {
      result.best = i;
    }
    if (less_violating(e, result.history[result.least_violating])) result.least_violating = i;
  }
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

// ------------------------------------------------------------------------------------------
// Outputs
// ------------------------------------------------------------------------------------------

std::string best_experiment_yaml(const TuningStudyConfig& s, const ControllerConfig& tuned) {
  const ExperimentConfig& ex = s.experiment;
  const ScenarioConfig& sc = ex.scenario;
  const PlantConfig& p = ex.plant;
  auto controller = [&](const std::string& name, const ControllerConfig& c) {
    return "  - {name: " + name + ", kind: " + to_string(c.kind) + ", backend: " + c.backend +
           ",\n     Q: " + yaml_list(c.Q.diagonal()) + ",\n     R: " + yaml_list(c.R.diagonal()) +
           ",\n     on_failure: " +
           (c.on_failure == FailurePolicyName::kHoldLastGain ? "hold-last-gain" : "lqr-gain") +
           ", warm_start: " + to_string(c.warm_start) +
           ", extrapolation_degree: " + std::to_string(c.extrapolation_degree) + "}\n";
  };
  std::ostringstream out;
  out << "# Written by `sdre tune " << s.path << "`: the tuned weights and the baseline ("
      << s.baseline.name << " of " << ex.path << ")\n"
      << "# on the study's scenario (its first initial state) and plant, every number with 17\n"
      << "# significant digits, so that `sdre run` on this file repeats the study's runs exactly.\n"
      << "arm: " << std::filesystem::absolute(ex.arm_path).lexically_normal().string() << "\n"
      << "scenario:\n"
      << "  q_target: " << yaml_list(sc.q_target) << "\n"
      << "  q_initial: " << yaml_list(s.initial_states[0].q) << "\n"
      << "  qdot_initial: " << yaml_list(s.initial_states[0].qdot) << "\n"
      << "  duration: " << number(sc.duration) << "\n"
      << "  sample_time: " << number(sc.sample_time) << "\n"
      << "  settling_band: " << number(sc.settling_band) << "\n"
      << "plant: {model: " << to_string(p.model)
      << ", coriolis: " << (p.coriolis ? "true" : "false")
      << ", switching: " << (p.switching ? "true" : "false")
      << ", method: " << to_string(p.integrator.method)
      << ",\n        rtol: " << number(p.integrator.rtol) << ", atol: " << number(p.integrator.atol)
      << ", max_steps: " << p.integrator.max_steps << "}\n"
      << "controllers:\n"
      << controller("tuned", tuned) << controller("baseline", s.baseline);
  return out.str();
}

nlohmann::json evaluation_json(const TuningEvaluation& e) {
  nlohmann::json constraints = nlohmann::json::object();
  for (const auto& c : e.constraints) {
    constraints[c.name] = {{"value", optional_json(c.value)},
                           {"limit", c.limit},
                           {"g", c.g},
                           {"satisfied", c.satisfied()}};
  }
  nlohmann::json states = nlohmann::json::array();
  for (const auto& st : e.states) {
    states.push_back({{"ok", st.ok},
                      {"reason", st.reason},
                      {"settling_time_s", optional_json(st.settling_time_s)},
                      {"smooth_settling_s", st.smooth_settling_s},
                      {"itae", st.itae},
                      {"peak_tension_N", st.peak_tension_N}});
  }
  return {{"x", vector_to_json(e.x)},
          {"Q", vector_to_json(e.q)},
          {"R", vector_to_json(e.r)},
          {"stage", e.stage},
          {"start", e.start},
          {"settling_time_s", optional_json(e.settling_time_s)},
          {"objective", e.objective},
          {"seen", e.seen},
          {"feasible", e.feasible},
          {"failed", e.failed},
          {"reason", e.reason},
          {"peak_tension_N", e.peak_tension_N},
          {"violation", e.violation()},
          {"constraints", constraints},
          {"states", states}};
}

nlohmann::json tuning_json(const TuningStudyConfig& s, const TuningResult& r,
                           const nlohmann::json& verification) {
  nlohmann::json out;
  out["status"] = r.status;
  out["study"] = s.resolved;
  out["evaluations"] = r.history.size();
  if (!r.history.empty()) {
    out["baseline"] = evaluation_json(r.history.front());
    const std::size_t best = r.best.value_or(r.least_violating);
    nlohmann::json b = evaluation_json(r.history[best]);
    b["evaluation"] = best;
    if (!r.best) {
      // No feasible point: the least-violating one, and which constraint binds.
      std::string binding;
      double worst = -std::numeric_limits<double>::infinity();
      for (const auto& c : r.history[best].constraints) {
        if (c.g > worst) {
          worst = c.g;
          binding = c.name;
        }
      }
      b["binding_constraint"] = binding;
      b["note"] = "no evaluated point satisfies every constraint: this is the least-violating one";
    }
    out["best"] = b;
    out["feasible_found"] = r.best.has_value();
  }
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& run : r.runs) {
    runs.push_back({{"stage", run.stage},
                    {"start", run.start},
                    {"algorithm", run.algorithm},
                    {"seed", run.seed},
                    {"status", run.status},
                    {"evaluations", run.evaluations}});
  }
  out["runs"] = runs;
  nlohmann::json history = nlohmann::json::array();
  for (const auto& e : r.history) history.push_back(evaluation_json(e));
  out["history"] = history;
  if (!verification.is_null()) out["verification"] = verification;
  out["timing"] = {{"seconds", r.seconds}, {"threads", r.threads}};
  return out;
}

}  // namespace sdre
