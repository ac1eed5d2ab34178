#include "solvers/care_engines.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "solvers/detail/balance.hpp"
#include "solvers/detail/lapack.hpp"
#include "solvers/detail/static_size.hpp"

namespace sdre::detail {
namespace {

double norm1(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  double best = 0.0;
  for (Eigen::Index j = 0; j < m.cols(); ++j) best = std::max(best, m.col(j).cwiseAbs().sum());
  return best;
}

}  // namespace

bool symplectic_balancing(const Eigen::Ref<const Eigen::MatrixXd>& a,
                          const Eigen::Ref<const Eigen::MatrixXd>& g,
                          const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::MatrixXd& m,
                          Eigen::VectorXd& sca, Eigen::VectorXd& d) {
  // SciPy solve_continuous_are, after Benner: balance |H| without its diagonal, then impose the
  // structure diag(D1, D1^{-1}) with D1 = 2^round((log2 d2 - log2 d1)/2).
  const int n = static_cast<int>(a.rows()), n2 = 2 * n;
  m.resize(n2, n2);
  sca.resize(n2);
  d.setOnes(n);
  // Plain loops: Eigen's block expressions on run-time sizes cost more than the 4 n^2 copies.
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      m(i, j) = std::abs(a(i, j));
      m(i, n + j) = std::abs(g(i, j));
      m(n + i, j) = std::abs(q(i, j));
      m(n + i, n + j) = std::abs(a(j, i));
    }
    m(j, j) = 0.0;
    m(n + j, n + j) = 0.0;
  }
  if (!balance_scaling(m, sca)) return false;  // dgebal's loop (JOB = 'S'), without its overhead
  for (int i = 0; i < n; ++i) {
    const double e = std::round(0.5 * (std::log2(sca(n + i)) - std::log2(sca(i))));
    d(i) = std::exp2(e);
  }
  return true;
}

void SchurCare::resize(int n) {
  if (n == n_) return;
  n_ = n;
  g_.resize(n, n);
  q_.resize(n, n);
  h_.resize(2 * n, 2 * n);
  m_.resize(2 * n, 2 * n);
  rhs_.resize(n, n);
  d_.resize(n);
  d_inverse_.resize(n);
  sca_.resize(2 * n);
  schur_.resize(2 * n);
  lu_.resize(n);
}

RiccatiStatus SchurCare::solve(const PreparedCare& care, const RiccatiSettings& settings,
                               Eigen::MatrixXd& x, double& rcond, std::string& detail) {
  const int n = care.n;
  resize(n);
  const Eigen::Ref<const Eigen::MatrixXd>& a = care.problem->A;  // a view, not a copy
  // Norm scaling (SB02MD SCAL = 'G'): X = s X~ solves A^T X~ + X~ A - X~ (s G) X~ + Q / s = 0.
  // s = sqrt(||Q|| / ||G||) rounded to a power of 2 gives both the norm sqrt(||Q|| ||G||), exactly.
  double s = 1.0;
  if (settings.norm_scaling && care.norm_q > 0.0 && care.norm_g > 0.0) {
    s = std::exp2(std::round(0.5 * std::log2(care.norm_q / care.norm_g)));
  }
  g_ = *care.G * s;
  q_ = care.problem->Q * (1.0 / s);
  // Symplectic balancing: A~ = D1 A D1^{-1}, G~ = D1 G D1, Q~ = D1^{-1} Q D1^{-1}, X = D1 X~ D1,
  // and H = [A~, -G~; -Q~, -A~^T] formed in the same pass. s and D1 are powers of 2: every
  // product with them and their reciprocals is exact, in any order, and no division is needed.
  if (!settings.balancing || !symplectic_balancing(a, g_, q_, m_, sca_, d_)) d_.setOnes();
  d_inverse_ = d_.cwiseInverse();
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double a_ij = a(i, j) * (d_(i) * d_inverse_(j));
      h_(i, j) = a_ij;
      h_(n + j, n + i) = -a_ij;
      h_(i, n + j) = -(g_(i, j) * (d_(i) * d_(j)));
      h_(n + i, j) = -(q_(i, j) * (d_inverse_(i) * d_inverse_(j)));
    }
  }
  // Without estimates, the QR iteration uses its own shifts only.
  const bool hinted =
      settings.shift_hints_min_n > 0 && n >= settings.shift_hints_min_n && shifts_.compute(h_);
  if (!schur_.compute(h_, true, hinted ? &shifts_.pairs() : nullptr)) {
    detail = "the QR iteration on the Hamiltonian did not converge";
    return RiccatiStatus::kNoConvergence;
  }
  const double norm_h = norm1(h_);
  const double axis = settings.imaginary_axis_tolerance * norm_h;
  for (int i = 0; i < 2 * n; ++i) {
    if (std::abs(schur_.eigenvalues_real()(i)) <= axis) {
      std::ostringstream msg;
      msg << "Hamiltonian eigenvalue " << schur_.eigenvalues_real()(i)
          << (schur_.eigenvalues_imag()(i) < 0 ? "" : "+") << schur_.eigenvalues_imag()(i)
          << "i (scaled) is within " << settings.imaginary_axis_tolerance
          << " ||H||_1 of the imaginary axis";
      detail = msg.str();
      return RiccatiStatus::kHamiltonianImaginaryAxis;
    }
  }
  const int stable = schur_.reorder_stable_first();
  if (stable < 0) {
    detail = "the Schur form of the Hamiltonian could not be reordered (eigenvalues too close)";
    return RiccatiStatus::kNoConvergence;
  }
  if (stable != n) {
    detail = "the Hamiltonian has " + std::to_string(stable) + " stable eigenvalues, " +
             std::to_string(n) + " needed";
    return RiccatiStatus::kHamiltonianImaginaryAxis;
  }
  // X~ U11 = U21  <=>  U11^T X~^T = U21^T.
  const Eigen::MatrixXd& u = schur_.u();
  lu_.lu() = u.topLeftCorner(n, n).transpose();
  const bool regular = lu_.factorize_in_place();
  rcond = regular ? lu_.rcond() : 0.0;
  if (!regular || !(rcond >= settings.min_rcond)) {
    std::ostringstream msg;
    msg << "U11 of the stable invariant subspace is singular to working precision (rcond " << rcond
        << ")";
    detail = msg.str();
    return RiccatiStatus::kSingularSolve;
  }
  rhs_ = u.bottomLeftCorner(n, n).transpose();
  lu_.solve(rhs_);
  x.resize(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) {
      const double v = 0.5 * (rhs_(i, j) + rhs_(j, i)) * s * d_(i) * d_(j);
      x(i, j) = v;
      x(j, i) = v;
    }
  }
  if (!x.allFinite()) {
    detail = "the solution overflowed";
    return RiccatiStatus::kSingularSolve;
  }
  return RiccatiStatus::kSuccess;
}

double exact_line_search(double alpha, double beta, double gamma) {
  // Near convergence R(X + tN) is dominated by (1 - t) R(X): f is convex around t = 1 and
  // Newton's method on f' from t = 1 finds the minimiser in a few steps.
  if (alpha > 0.0 && std::abs(beta) <= 1e-4 * alpha && gamma <= 1e-4 * alpha) {
    double t = 1.0;
    for (int it = 0; it < 3; ++it) {
      const double d1 =
          4 * gamma * t * t * t + 6 * beta * t * t + (2 * alpha - 4 * beta) * t - 2 * alpha;
      const double d2 = 12 * gamma * t * t + 12 * beta * t + 2 * alpha - 4 * beta;
      if (!(d2 > 0.0)) break;
      t -= d1 / d2;
    }
    if (t >= 0.0 && t <= 2.0) return t;
  }
  auto f = [&](double t) {
    return alpha * (1 - t) * (1 - t) - 2 * beta * (1 - t) * t * t + gamma * t * t * t * t;
  };
  // f'(t) = 4 gamma t^3 + 6 beta t^2 + (2 alpha - 4 beta) t - 2 alpha; f'(0) = -2 alpha <= 0.
  double best_t = 1.0, best_f = f(1.0);
  auto consider = [&](double t) {
    if (!(t >= 0.0 && t <= 2.0)) return;
    const double v = f(t);
    if (v < best_f) {
      best_f = v;
      best_t = t;
    }
  };
  consider(2.0);
  const double c3 = 4 * gamma, c2 = 6 * beta, c1 = 2 * alpha - 4 * beta, c0 = -2 * alpha;
  auto df = [&](double t) { return ((c3 * t + c2) * t + c1) * t + c0; };
  auto ddf = [&](double t) { return (3 * c3 * t + 2 * c2) * t + c1; };
  // Roots of f' in [0, 2]: bracket on a grid, then safeguarded Newton/bisection.
  constexpr int kGrid = 16;
  double lo = 0.0, flo = df(0.0);
  for (int k = 1; k <= kGrid; ++k) {
    const double hi = 2.0 * k / kGrid;
    const double fhi = df(hi);
    if ((flo <= 0.0 && fhi >= 0.0) || (flo >= 0.0 && fhi <= 0.0)) {
      double a = lo, b = hi, fa = flo;
      double t = 0.5 * (a + b);
      for (int it = 0; it < 60; ++it) {
        const double ft = df(t);
        if (ft == 0.0) break;
        if ((fa < 0.0) == (ft < 0.0)) {
          a = t;
          fa = ft;
        } else {
          b = t;
        }
        const double d = ddf(t);
        double next = d != 0.0 ? t - ft / d : 0.5 * (a + b);
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        if (std::abs(next - t) <= 1e-16 * std::max(1.0, t)) {
          t = next;
          break;
        }
        t = next;
      }
      consider(t);
    }
    lo = hi;
    flo = fhi;
  }
  return best_t;
}

void NewtonCare::resize(int n) {
  if (n == n_) return;
  n_ = n;
  r_.resize(n, n);
  work_.resize(n, n);
  ac_.resize(n, n);
  step_.resize(n, n);
  v_.resize(n, n);
  gn_.resize(n, n);
  best_.resize(n, n);
  lyapunov_.resize(n);
}

NewtonOutcome NewtonCare::iterate(const PreparedCare& care, const RiccatiSettings& settings,
                                  Eigen::MatrixXd& x, int max_steps, double tolerance,
                                  bool require_small_step, LyapunovSolver* first_step_lyapunov,
                                  bool first_step_lyapunov_reused) {
  const int n = care.n;
  resize(n);
  if (lyapunov_.settings().kronecker_max_n != settings.kronecker_max_n ||
      lyapunov_.settings().estimate_rcond) {
    LyapunovSettings ls;
    ls.kronecker_max_n = settings.kronecker_max_n;
    ls.estimate_rcond = false;  // estimated once, for the last step
    lyapunov_ = LyapunovSolver(ls);
    lyapunov_.resize(n);
  }
  NewtonOutcome out;
  with_static_size<2, 3, 4>(n, [&](auto size) {
    out = iterate_sized<size()>(care, settings, x, max_steps, tolerance, require_small_step,
                                first_step_lyapunov, first_step_lyapunov_reused);
  });
  return out;
}

// The iteration, written once on views of the workspaces with the size kN fixed at compile time
// when it is one of the small sizes (0: run-time size): the 4 x 4 products, norms and updates of
// the SDRE loop are then unrolled instead of going through Eigen's dynamic-size dispatch.
template <int kN>
NewtonOutcome NewtonCare::iterate_sized(const PreparedCare& care, const RiccatiSettings& settings,
                                        Eigen::MatrixXd& x_matrix, int max_steps, double tolerance,
                                        bool require_small_step,
                                        LyapunovSolver* first_step_lyapunov,
                                        bool first_step_lyapunov_reused) {
  constexpr int kSize = kN > 0 ? kN : Eigen::Dynamic;
  using View = Eigen::Map<Eigen::Matrix<double, kSize, kSize>>;
  using ConstView = Eigen::Map<const Eigen::Matrix<double, kSize, kSize>>;
  const int n = care.n;
  const ConstView g(care.G->data(), n, n);
  const Eigen::Ref<const Eigen::MatrixXd>& a_ref = care.problem->A;
  const Eigen::Ref<const Eigen::MatrixXd>& q = care.problem->Q;
  View x(x_matrix.data(), n, n), r(r_.data(), n, n), work(work_.data(), n, n);
  View step(step_.data(), n, n), v(v_.data(), n, n), gn(gn_.data(), n, n);
  View best(best_.data(), n, n), ac(ac_.data(), n, n);
  auto residual_of = [&](const Eigen::MatrixXd& xx) {
    return care_residual(a_ref, *care.G, q, xx, r_, work_, care.norm_q);
  };
  auto norm1_of = [](const auto& m) { return m.cwiseAbs().colwise().sum().maxCoeff(); };
  LyapunovSolver* first = first_step_lyapunov;
  LyapunovSolver* last = &lyapunov_;
  NewtonOutcome out;
  out.rcond = std::numeric_limits<double>::quiet_NaN();
  out.residual = residual_of(x_matrix);
  double last_step = std::numeric_limits<double>::infinity();
  double chord_error = std::numeric_limits<double>::infinity();
  auto symmetrise = [n](View& m) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < j; ++i) m(i, j) = m(j, i) = 0.5 * (m(i, j) + m(j, i));
  };
  auto done = [&](bool converged) {
    out.converged = converged;
    if (out.iterations > 0 && settings.estimate_rcond) {
      // NaN after a Bartels-Stewart step (no single linear solve to estimate): not a failure.
      // A converged X is judged by its residual and its closed loop (finish()), not by the
      // operator's unscaled rcond: A = diag(1, 2), B = (1, 1e-9) has a Kronecker rcond of
      // 3.8e-30 from scaling alone, with closed-loop poles -1.41 and -2 (review).
      out.rcond = last->rcond();
      if (!converged && !std::isnan(out.rcond) && !(out.rcond >= last->settings().min_rcond)) {
        out.status = RiccatiStatus::kNoConvergence;
        out.singular_operator = true;
      }
    }
    return out;
  };
  // Chord steps: corrections X <- X + C with an already factorised Lyapunov operator
  // L(Y) = Ac^T Y + Y Ac, each one triangular solve of L(C) = -R(X) and no factorisation. The
  // operator is off by O(||X - X_op||), so the chord iteration contracts linearly, by about
  // rho = ||C_k|| / ||C_{k-1}|| per step (3e-4 to 6e-4 after a Newton step on the paper's
  // sweep), and the error left after C_k is about rho / (1 - rho) ||C_k||: chord_error, relative
  // to ||X||. After a Newton step of relative size s, C_1 needs no residual evaluation,
  // R(X + tN) = (1 - t) R(X) - t^2 N G N gives C_1 = (1 - t) N + t^2 L^{-1}(N G N), the error of
  // the new X to second order, and its error estimate is ||C_1|| max(s, ||C_1||). work holds C_1 on
  // entry; previous_size is the relative size of the correction before it (NaN: none).
  enum class ChordEnd { kConverged, kWorse, kSlow };
  constexpr double kMaxChordRate = 0.1;
  auto chord_steps = [&](double previous_size, double newton_step, int max_chords) {
    for (int chord = 0; chord < max_chords && out.iterations < max_steps; ++chord) {
      const double x_size = norm1_of(x);
      const double size = norm1_of(work);
      const double predicted = x_size > 0.0 ? size / x_size : size;
      double rate = std::numeric_limits<double>::quiet_NaN();
      if (std::isnan(previous_size)) {
        chord_error = std::numeric_limits<double>::infinity();
      } else {
        rate = previous_size > 0.0 ? predicted / previous_size : 0.0;
        chord_error = (chord == 0 && !std::isnan(newton_step))
                          ? predicted * std::max(newton_step, predicted)
                          : predicted * rate / std::max(1.0 - rate, 0.5);
        if (chord_error > settings.predicted_error_tolerance && rate > kMaxChordRate)
          return ChordEnd::kSlow;
        if (chord > 0 || std::isnan(newton_step)) out.chord_rate = std::max(out.chord_rate, rate);
      }
      best = x;
      x += work;
      symmetrise(x);
      ++out.iterations;  // iterations count the corrections applied, Newton and chord
      const double previous = out.residual;
      out.residual = residual_of(x_matrix);
      if (!(out.residual <= previous)) {
        x = best;  // the correction made it worse: keep the better iterate
        out.residual = residual_of(x_matrix);
        return ChordEnd::kWorse;
      }
      if (out.residual <= tolerance && chord_error <= settings.predicted_error_tolerance)
        return ChordEnd::kConverged;
      previous_size = predicted;
      if (last->resolve(r_, work_) != LyapunovStatus::kSuccess) return ChordEnd::kSlow;
    }
    return ChordEnd::kSlow;
  };
  bool first_is_exact = first != nullptr;
  if (require_small_step && first != nullptr && first_step_lyapunov_reused) {
    // A reused operator: chord steps from the warm start; a fresh Newton step if they falter.
    first_is_exact = false;
    last = first;
    constexpr int kMaxReusedChordSteps = 6;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (first->resolve(r_, work_) == LyapunovStatus::kSuccess) {
      const ChordEnd end = chord_steps(nan, nan, kMaxReusedChordSteps);
      if (end == ChordEnd::kConverged) return done(true);
    }
    // Newton's steps keep A - G X Hurwitz from a stabilising X (Kleinman), which the warm start
    // is (certified) and the chord iterates need not be: from one of them they converged to
    // another solution of the CARE (review). So they start from the warm start again (x's value
    // on entry: a reused operator comes with a warm start only).
    if (out.iterations > 0) {
      x = ConstView(care.warm_start->data(), n, n);
      out.residual = residual_of(x_matrix);  // r_ too, the first Newton step's right-hand side
    }
    out.chord_rate = std::numeric_limits<double>::infinity();  // the next solve refactorises
    chord_error = std::numeric_limits<double>::infinity();
  }
  for (;;) {
    if (out.residual <= tolerance &&
        (!require_small_step || last_step <= settings.step_acceptance ||
         chord_error <= settings.predicted_error_tolerance)) {
      return done(true);
    }
    if (out.iterations >= max_steps) return done(false);
    LyapunovStatus ls = LyapunovStatus::kSuccess;
    if (out.iterations == 0 && first_is_exact) {
      last = first;
      ls = first->resolve(r_, step_);
    } else {
      last = &lyapunov_;
      ac = a_ref;  // a_ref may have an outer stride (a block of a larger matrix)
      ac.noalias() -= g * x;
      ls = lyapunov_.solve(ac_, r_, step_);
    }
    if (ls != LyapunovStatus::kSuccess) {
      out.status = RiccatiStatus::kNoConvergence;
      return out;
    }
    gn.noalias() = g * step;
    v.noalias() = step * gn;
    const double alpha = r.squaredNorm();
    const double beta = (r.array() * v.array()).sum();
    const double gamma = v.squaredNorm();
    const double t = exact_line_search(alpha, beta, gamma);
    best = x;
    x.noalias() += t * step;
    symmetrise(x);
    ++out.iterations;
    const double x_size = norm1_of(x);
    const double step_size = std::abs(t) * norm1_of(step);
    const double step_relative = x_size > 0.0 ? step_size / x_size : step_size;
    if (require_small_step) {
      constexpr int kMaxChordSteps = 3;
      gn = -v;
      if (last->resolve(gn_, work_) == LyapunovStatus::kSuccess) {
        work = t * t * work + (1.0 - t) * step;
        const int applied = out.iterations;
        const ChordEnd end = chord_steps(step_relative, step_relative, kMaxChordSteps);
        if (end == ChordEnd::kConverged) return done(true);
        // A chord step that raised the residual was undone. Near the solution that is rounding
        // level; far from it (a warm start from a distant sample), a Newton step follows.
        if (end == ChordEnd::kWorse && out.residual <= tolerance) return done(true);
        if (out.iterations > applied) {
          // The residual of x is current; a Newton step with a fresh operator from here.
          last_step = step_relative;
          continue;
        }
      }
    }
    out.residual = residual_of(x_matrix);
    // Progress is judged on what the line search minimised, ||R||_F^2 (alpha before the step):
    // the normalised residual also moves with ||X|| and may rise on a damped step far from the
    // solution (a warm start from a distant sample), which is not rounding level.
    const double after = r.squaredNorm();
    if (!(after < alpha)) {
      // No progress (rounding level): keep the better iterate.
      if (!(after <= alpha)) {
        x = best;
        out.residual = residual_of(x_matrix);
      }
      return done(out.residual <= tolerance);
    }
    last_step = step_relative;
    if (step_size <= settings.step_tolerance * x_size) return done(true);
  }
}

}  // namespace sdre::detail
