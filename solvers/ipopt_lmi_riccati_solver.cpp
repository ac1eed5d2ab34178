// The ipopt-lmi backend: the stabilising CARE solution as the maximal solution of the Riccati LMI
//
//     maximise trace X  s.t.  [[A^T X + X A + Q, X B], [B^T X, R]] >= 0,
//
// solved by Ipopt. It is the slow, independent route (no Schur form, no Newton polish of the
// CARE): use it to cross-check the direct backends, not in the 1 kHz loop.
//
// Formulation. With R > 0 the LMI is, by its Schur complement, Ric(X) = A^T X + X A + Q - X G X
// >= 0 (G = B R^{-1} B^T), and for a stabilisable (A, B) every such X satisfies X <= X+, the
// stabilising solution, with Ric(X+) = 0: X+ is the unique maximiser of trace X. Ipopt has no
// PSD cone, so the constraint is written with a lower-triangular factor L as extra variables:
//
//     minimise -trace X  over (vech X, vech L)  s.t.  vech(Ric(X) - L L^T) = 0.
//
// The optimum is on the boundary of the cone (Ric(X+) = 0, so L = 0) - as a conic problem it is
// degenerate there, which is what makes a barrier method slow and inaccurate on the LMI itself.
// In the factor form it is not: the Jacobian of the constraints in X is the Lyapunov operator
// dX -> Ac^T dX + dX Ac (Ac = A - G X+ Hurwitz, so invertible), hence LICQ holds at L = 0; the
// multiplier is the symmetric W with Ac W + W Ac^T = I, i.e. W < 0, and the Hessian of the
// Lagrangian in L is -2 W (x) I > 0 on the null space of the Jacobian: second-order sufficiency
// holds. The optimum is a nondegenerate KKT point of an equality-constrained NLP (no bounds,
// no inequalities), where Ipopt's Newton steps converge quadratically. The Jacobian and the
// Hessian of the Lagrangian are exact (bilinear forms: -2 tr(W dX G dX) and -2 tr(W dL dL^T)).
//
// Other KKT points exist (any solution of the CARE with a non-Hurwitz Ac, e.g. the
// anti-stabilising one, which minimises trace X); Ipopt's inertia correction steers away from
// maxima of its objective, and finish() rejects a non-stabilising X (kNoConvergence).
//
// Scaling, in two steps, both exact in exact arithmetic (the LMI is invariant under them):
// 1. Balancing (settings().balancing, on by default): the Schur backend's symplectic balancing of
//    the Hamiltonian by powers of 2, a diagonal state similarity x = D^{-1} z with A~ = D A D^{-1},
//    G~ = D G D, Q~ = D^{-1} Q D^{-1}, X = D X~ D. It matters on the paper's SDRE: x = [dq; dq'],
//    A = [[0, I], [-K, -D]] with ||K|| ~ 3e4, and X has a position block of ~0.3 and a velocity
//    block of ~1e-4. Norm scaling alone left an NLP with entries of X from 1e-4 to 1e5 and Ipopt
//    failed on every cold start and on 2/3 of the warm ones; balanced (D = 128 on the positions,
//    1 on the velocities) all converge (numbers in README_ipopt.md).
// 2. Norm scaling (SB02MD's) of the balanced problem: X~ = alpha Xs with alpha =
//    sqrt(||Q~|| / ||G~||), and the CARE divided by c = max(||A~||, sqrt(||Q~|| ||G~||)), so the
//    NLP has coefficients of order one.
//
// Cold start: Ipopt from X = 0 can wander off (measured: 2 of 10 random n = 5, 6, m = 1
// problems diverged), because X = 0 need not be stabilising. A continuation in a shift fixes it:
// solve the LMI of A - sigma I for sigma = 1.5, 0.75, ... 0.0234, then 0, each stage from the
// previous stage's X (for sigma > ||A_s|| X = 0 is stabilising). A warm start is one stage.
//
// Start of a stage: Xs0 = the warm start / alpha (or 0), L0 = chol(Ric_s(Xs0) + shift I), the shift
// the least that makes lambda_min >= 1e-2 ||Ric_s(Xs0)||: a feasible start when Ric_s(Xs0) is that
// definite already (X = 0 with Q > 0), and always a nonsingular L0, so the objective, not a
// plain Newton iteration on Ric(X) = 0, drives the first steps. The multipliers start at the W of
// the KKT conditions in X at Xs0 (Ac0 W + W Ac0^T = I, Ac0 = A_s - G_s Xs0), when Xs0 is
// stabilising (W < 0); otherwise at Ipopt's least-squares estimate. Without it Ipopt's first
// estimate, a compromise between the conditions in X and in L at L0 != 0, need not be negative
// definite, the Hessian needs inertia correction and the first steps wander (measured: 2.3x the
// Ipopt iterations on the paper's sweep, and the cold random n = 6, m = 1 problem did not
// converge at all).
//
// No polishing: result.X is Ipopt's X, and result.residual its honest CARE residual. Ipopt's
// iteration count goes to result.iterations; a failure of Ipopt is kNoConvergence with Ipopt's
// status in words in result.detail. Ipopt's max_iter is 10 * settings.max_iterations (500).
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include "solvers/care_engines.hpp"
#include "solvers/ipopt_nlp.hpp"
#include "solvers/lmi_factor.hpp"
#include "solvers/lyapunov.hpp"
#include "solvers/riccati_backends.hpp"

namespace sdre {
namespace {

class RiccatiLmiNlp final : public SmoothNlp {
 public:
  RiccatiLmiNlp(Eigen::MatrixXd a, Eigen::MatrixXd g, Eigen::MatrixXd q, const Eigen::MatrixXd& x0)
      : v_(static_cast<int>(a.rows())),
        factor_{v_, v_.size},
        a_(std::move(a)),
        g_(std::move(g)),
        q_(std::move(q)) {
    x0_.resize(2 * v_.size);
    v_.pack(x0, x0_.head(v_.size));
    Eigen::MatrixXd s0 = ric(x0);
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s0).eigenvalues()(0);
    const double size = std::max({s0.norm(), q_.norm(), 1e-3});
    s0.diagonal().array() += std::max(0.0, 1e-2 * size - lmin);
    const Eigen::MatrixXd l0 = s0.llt().matrixL();
    v_.pack(l0, x0_.tail(v_.size));
    // Multipliers: the W that makes the Lagrangian stationary in X at X0, Ac W + W Ac^T = I with
    // Ac = A - G X0, if X0 is stabilising (then W < 0, the Hessian in L, -2 W (x) I, is positive
    // definite, and the first step is a good one); otherwise Ipopt's own least-squares estimate.
    LyapunovSolver lyapunov;
    Eigen::MatrixXd w;
    const Eigen::MatrixXd act = (a_ - g_ * x0).transpose();
    if (lyapunov.solve(act, -Eigen::MatrixXd::Identity(v_.n, v_.n), w) ==
            LyapunovStatus::kSuccess &&
        w.allFinite() &&
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(w).eigenvalues().maxCoeff() < 0.0) {
      lambda0_.resize(v_.size);
      for (int r = 0; r < v_.size; ++r)
        lambda0_(r) = (v_.row[r] == v_.col[r] ? 1.0 : 2.0) * w(v_.row[r], v_.col[r]);
    }
  }

  bool starting_multipliers(Eigen::Ref<Eigen::VectorXd> lambda) override {
    if (lambda0_.size() == 0) return false;
    lambda = lambda0_;
    return true;
  }

  const detail::Vech& vech() const { return v_; }
  int num_variables() const override { return 2 * v_.size; }
  int num_constraints() const override { return v_.size; }
  void bounds(Eigen::Ref<Eigen::VectorXd> xl, Eigen::Ref<Eigen::VectorXd> xu,
              Eigen::Ref<Eigen::VectorXd> gl, Eigen::Ref<Eigen::VectorXd> gu) const override {
    detail::free_variables_zero_constraints(xl, xu, gl, gu);
  }
  void starting_point(Eigen::Ref<Eigen::VectorXd> x) const override { x = x0_; }

  double objective(const Eigen::Ref<const Eigen::VectorXd>& x) override {
    double t = 0.0;
    for (int r = 0; r < v_.size; ++r)
      if (v_.row[r] == v_.col[r]) t -= x(r);
    return t;
  }
  void gradient(const Eigen::Ref<const Eigen::VectorXd>&,
                Eigen::Ref<Eigen::VectorXd> grad) override {
    grad.setZero();
    for (int r = 0; r < v_.size; ++r)
      if (v_.row[r] == v_.col[r]) grad(r) = -1.0;
  }
  void constraints(const Eigen::Ref<const Eigen::VectorXd>& x,
                   Eigen::Ref<Eigen::VectorXd> c) override {
    const Eigen::MatrixXd X = v_.symmetric(x.head(v_.size));
    const Eigen::MatrixXd L = v_.lower(x.tail(v_.size));
    v_.pack(ric(X) - L * L.transpose(), c);
  }

  // Row (i, j) of the constraints depends on X_kl iff {i, j} and {k, l} meet.
  void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const override {
    for (int r = 0; r < v_.size; ++r)
      for (int s = 0; s < v_.size; ++s)
        if (meet(r, s)) {
          rows.push_back(r);
          cols.push_back(s);
        }
    factor_.jacobian_structure(rows, cols);
  }
  void jacobian_values(const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> values) override {
    const Eigen::MatrixXd X = v_.symmetric(x.head(v_.size));
    const Eigen::MatrixXd ac = a_ - g_ * X;
    int e = 0;
    for (int r = 0; r < v_.size; ++r) {
      const int i = v_.row[r], j = v_.col[r];
      for (int s = 0; s < v_.size; ++s) {
        if (!meet(r, s)) continue;
        // (Ac^T D + D Ac)_ij for D = E_kl + E_lk (E_kk on the diagonal).
        const int k = v_.row[s], l = v_.col[s];
        double d = 0.0;
        for (int pass = 0; pass < (k == l ? 1 : 2); ++pass) {
          const int p = pass == 0 ? k : l, q = pass == 0 ? l : k;
          if (j == q) d += ac(p, i);
          if (i == p) d += ac(q, j);
        }
        values(e++) = d;
      }
    }
    factor_.jacobian_values(v_.lower(x.tail(v_.size)), values.data() + e);
  }

  bool has_hessian() const override { return true; }
  // Lower triangle: the dense X block, then the factor's block (no cross terms).
  void hessian_structure(std::vector<int>& rows, std::vector<int>& cols) const override {
    for (int r = 0; r < v_.size; ++r)
      for (int s = 0; s <= r; ++s) {
        rows.push_back(r);
        cols.push_back(s);
      }
    factor_.hessian_structure(rows, cols);
  }
  // The objective is linear; <W, -X G X> has the second derivative -2 tr(W D1 G D2), and with
  // D1 = sum of E_ab over the pairs of r, D2 = sum of E_cd over those of s, tr(W E_ab G E_cd) =
  // G_bc W_da.
  void hessian_values(const Eigen::Ref<const Eigen::VectorXd>&, double,
                      const Eigen::Ref<const Eigen::VectorXd>& lambda,
                      Eigen::Ref<Eigen::VectorXd> values) override {
    const Eigen::MatrixXd W = v_.multipliers(lambda);
    int e = 0;
    for (int r = 0; r < v_.size; ++r)
      for (int s = 0; s <= r; ++s) {
        const int k = v_.row[r], l = v_.col[r], p = v_.row[s], q = v_.col[s];
        double h = 0.0;
        for (int u = 0; u < (k == l ? 1 : 2); ++u) {
          const int a = u == 0 ? k : l, b = u == 0 ? l : k;
          for (int w = 0; w < (p == q ? 1 : 2); ++w) {
            const int c = w == 0 ? p : q, d = w == 0 ? q : p;
            h += g_(b, c) * W(d, a);
          }
        }
        values(e++) = -2.0 * h;
      }
    factor_.hessian_values(W, values.data() + e);
  }

 private:
  bool meet(int r, int s) const {
    const int i = v_.row[r], j = v_.col[r], k = v_.row[s], l = v_.col[s];
    return i == k || i == l || j == k || j == l;
  }
  Eigen::MatrixXd ric(const Eigen::MatrixXd& X) const {
    const Eigen::MatrixXd xa = X * a_;
    return xa + xa.transpose() + q_ - X * g_ * X;
  }

  detail::Vech v_;
  detail::FactorTerm factor_;
  Eigen::MatrixXd a_, g_, q_;
  Eigen::VectorXd x0_, lambda0_;
};

class IpoptLmiRiccatiSolver final : public RiccatiSolver {
 public:
  using RiccatiSolver::RiccatiSolver;
  std::string name() const override { return "ipopt-lmi"; }

 private:
  void do_solve(const PreparedCare& care, RiccatiResult& result) override {
    const RiccatiProblem& p = *care.problem;
    const int n = care.n;
    // Balancing: a diagonal state similarity by powers of 2 (exact in floating point), as the
    // Schur backend's, computed on |H| with Q and G at equal norms. The LMI is invariant under it.
    Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
    if (settings().balancing && care.norm_q > 0.0 && care.norm_g > 0.0) {
      const double s = std::exp2(std::round(0.5 * std::log2(care.norm_q / care.norm_g)));
      Eigen::MatrixXd m;
      Eigen::VectorXd sca;
      if (!detail::symplectic_balancing(p.A, s * *care.G, p.Q / s, m, sca, d)) d.setOnes();
    }
    Eigen::MatrixXd ab = p.A, gb = *care.G, qb = p.Q;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        ab(i, j) *= d(i) / d(j);
        gb(i, j) *= d(i) * d(j);
        qb(i, j) /= d(i) * d(j);
      }
    const double nq = qb.cwiseAbs().colwise().sum().maxCoeff();
    const double ng = gb.cwiseAbs().colwise().sum().maxCoeff();
    const double na = ab.cwiseAbs().colwise().sum().maxCoeff();
    const double alpha = (nq > 0.0 && ng > 0.0) ? std::sqrt(nq / ng) : 1.0;
    const double c = std::max({na, std::sqrt(nq * ng), 1e-300});
    const Eigen::MatrixXd a = ab / c, g = (alpha / c) * gb, q = qb / (alpha * c);
    // X = D1 (alpha Xs) D1.
    const Eigen::VectorXd dinv = d.cwiseInverse();
    result.warm_started = care.warm_start != nullptr;
    IpoptOptions o;
    // On the normalised problem; Newton's quadratic convergence leaves X far more accurate than
    // these (measured: 1e-13 relative to Schur and better on well-conditioned problems).
    o.tol = 1e-12;
    o.acceptable_tol = 1e-10;
    o.constr_viol_tol = 1e-12;
    o.dual_inf_tol = 1e-10;
    o.max_iterations = 10 * settings().max_iterations;
    // Cold: continuation in a shift, A - sigma I for sigma = 1.5 (> ||A_s||_1, so X = 0 is
    // stabilising), 0.75, ..., then 0, each stage started from the previous X.
    std::vector<double> shifts;
    if (care.warm_start == nullptr)
      for (double sigma = 1.5; sigma > 0.01; sigma *= 0.5) shifts.push_back(sigma);
    shifts.push_back(0.0);
    Eigen::MatrixXd xs =
        care.warm_start != nullptr
            ? Eigen::MatrixXd(dinv.asDiagonal() * *care.warm_start * dinv.asDiagonal() / alpha)
            : Eigen::MatrixXd::Zero(n, n);
    const detail::Vech vech(care.n);
    result.iterations = 0;
    for (double sigma : shifts) {
      const Eigen::MatrixXd shifted = a - sigma * Eigen::MatrixXd::Identity(care.n, care.n);
      RiccatiLmiNlp nlp(shifted, g, q, xs);
      const IpoptOutcome out = solve_with_ipopt(nlp, o);
      result.iterations += out.iterations;
      if (!out.success) {
        std::ostringstream msg;
        msg << "Ipopt: " << out.status << " after " << out.iterations << " iterations (KKT error "
            << out.kkt_error << ")";
        if (sigma > 0.0) msg << " at the continuation shift " << sigma;
        result.status = RiccatiStatus::kNoConvergence;
        result.detail = msg.str();
        return;
      }
      xs = vech.symmetric(out.x.head(vech.size));
    }
    result.X = d.asDiagonal() * (alpha * xs) * d.asDiagonal();
    finish(care, result);
  }
};

}  // namespace

namespace detail {
std::unique_ptr<RiccatiSolver> make_ipopt_lmi_riccati_solver(const RiccatiSettings& settings) {
  require_ipopt();  // a missing plugin is an error at creation, not at the first sample
  return std::make_unique<IpoptLmiRiccatiSolver>(settings);
}
}  // namespace detail
}  // namespace sdre
