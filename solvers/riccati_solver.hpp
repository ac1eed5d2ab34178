#pragma once
// Continuous algebraic Riccati equation (CARE), paper eq. (5) at every sample:
//     A^T X + X A - X G X + Q = 0,   G = B R^{-1} B^T,
// for the stabilising solution X (A - G X Hurwitz), with the gain K = R^{-1} B^T X.
//
// One interface, several backends (Drake SolverBase::Solve -> DoSolve): the public non-virtual
// solve() validates the problem once (finite, shapes, Q symmetric PSD, R symmetric PD), forms G,
// checks stabilisability (a PBH test, or a warm start X0 with A - G X0 Hurwitz as its certificate)
// and then calls the backend's private do_solve(). Numerical outcomes are a RiccatiStatus in the
// result, never an exception; a failed solve returns X and K filled with NaN, never a silently
// wrong X. Backends are final classes created by name with make_riccati_solver().
//
// Hot path: a solver keeps its workspaces, so after the first call for a given (n, m)
// solve(problem, warm_start, result) allocates nothing.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "solvers/lyapunov.hpp"
#include "solvers/real_schur.hpp"
#include "solvers/stabilisability.hpp"

namespace sdre {

enum class RiccatiStatus {
  kSuccess,
  kInputNotFinite,      // an entry of A, B, Q, R or the warm start is NaN or infinite
  kShapesInconsistent,  // A not n x n, B not n x m, Q not n x n, R not m x m, warm start not n x n
  kQNotSymmetricPsd,    // Q must be symmetric positive semidefinite
  kRNotSymmetricPd,     // R must be symmetric positive definite (and not singular in practice)
  kNotStabilisable,     // (A, B) has an uncontrollable mode with Re lambda >= 0
  kHamiltonianImaginaryAxis,  // Hamiltonian eigenvalues on/near the imaginary axis: no stabilising
                              // X
  kSingularSolve,             // U11 of the stable subspace singular: X would be meaningless
  kNoConvergence,             // an iteration (QR, Newton) did not reach its tolerance
};

// In words a control engineer uses, e.g. "(A, B) is not stabilisable".
std::string to_string(RiccatiStatus status);

struct RiccatiSettings {
  // Newton-Kleinman: stop when the normalised residual (see RiccatiResult) is at most this.
  double residual_tolerance = 1e-13;
  // Newton-Kleinman: also stop when the step ||t N||_1 <= step_tolerance * ||X||_1 (rounding
  // level).
  double step_tolerance = 1e-15;
  // Newton-Kleinman from a warm start: the residual alone is not enough, because on a stiff
  // problem (the paper's SDRE: ||A|| = 3e4, tiny Q) a residual of 1e-15 still allowed a relative
  // error of 1e-7 in X (measured with the residual of norm bounds, before the seventeenth session).
  // A warm start therefore takes at least one step, and converges when the residual is below
  // residual_tolerance and the last relative step is below this: Newton's quadratic convergence
  // then leaves an error of about (step)^2 times a problem constant.
  double step_acceptance = 1e-7;
  // Newton-Kleinman from a warm start: also converged when the residual is below
  // residual_tolerance and the estimated relative error after a chord step is at most this.
  // After each Newton step, up to three chord steps reuse its factorised Lyapunov operator (one
  // triangular solve each, no factorisation); they contract linearly at a rate rho measured from
  // successive corrections, and the error left after a correction C is estimated as
  // rho / (1 - rho) ||C|| relative to ||X||. With a freshly factorised operator, a warm start from
  // the previous sample of the paper's sweep takes one Newton step and three chord steps (rho
  // about 6e-4); with a reused one (max_reused_chord_rate), chord steps alone. The sweep stays
  // within 1.2e-13 of the Schur solution (tests/solvers/riccati_solver_test.cpp, "backends agree").
  double predicted_error_tolerance = 1e-13;
  // Newton-Kleinman: iteration limit (a warm start from the previous sample needs 1-3).
  int max_iterations = 50;
  // Schur: refine by up to this many Newton steps when the residual exceeds refinement_threshold,
  // the Newton-Kleinman backend's residual_tolerance: both deliver an X within 1e-13. (At 1e-14,
  // 56 of 60 samples of the paper's sweep took a step, from a forward error of 2.5e-15 to
  // 5.3e-16 at the median, and a cold solve cost 1.5 times as much.)
  int refinement_steps = 2;
  double refinement_threshold = 1e-13;
  // Schur: scale Q and G to equal norms (SLICOT SB02MD's SCAL = 'G' in its sqrt form).
  bool norm_scaling = true;
  // Schur and ipopt-lmi: symplectic diagonal balancing of the Hamiltonian by powers of 2 (SciPy's
  // balanced=True), a state similarity x = D1^{-1} z; ipopt-lmi solves the LMI of the balanced
  // problem (without it, it fails on the paper's SDRE: ||A|| 3e4, X's blocks 1e4 apart).
  bool balancing = true;
  // Schur: shifts for the QR iteration on the Hamiltonian from Van Loan's square-reduced
  // eigenvalue estimates (detail/hamiltonian_shifts), the unstable ones first so that the stable
  // block leads without reordering, for n >= this (0: never). On the paper's SDRE: 5 sweeps
  // instead of 15, 21 % fewer instructions per solve. Not below n = 3: on CAREX 1.2 and 2.4 (n = 2)
  // the other rounding path fell behind SB02MD's accuracy (solvers/README.md).
  int shift_hints_min_n = 3;
  // Hamiltonian eigenvalues with |Re| <= this * ||H||_1 count as on the axis. A pair on the axis
  // is a 2x2 Jordan block whose computed real parts are O(sqrt(eps)) = 1.5e-8: the default sits
  // above that, and far below the slowest closed-loop pole of a sane SDRE.
  double imaginary_axis_tolerance = 1e-7;
  // U11 with a smaller reciprocal condition number is singular (SB02MD uses eps).
  double min_rcond = 2.220446049250313e-16;
  // Every backend: a result whose normalised residual exceeds this is a failure (kNoConvergence).
  double max_accepted_residual = 1e-8;
  // Q symmetric: ||Q - Q^T||_1 <= symmetry_tolerance * ||Q||_1 (likewise R).
  double symmetry_tolerance = 1e-12;
  // Q PSD: every eigenvalue of Q >= -psd_tolerance * ||Q||_1.
  double psd_tolerance = 1e-12;
  // R PD: its Cholesky factor exists and rcond(R) >= r_min_rcond, or that of D^-1/2 R D^-1/2,
  // D = diag(R) (a regular R with a wide spread of scales).
  double r_min_rcond = 1e-14;
  // Stabilisability test tolerances (see stabilisability.hpp).
  StabilisabilitySettings stabilisability{};
  // Reuse the checks of the previous call for inputs that are exactly (bitwise-value) equal to
  // it: Q and R (symmetry, PSD pivots, Cholesky of R and its rcond, finiteness) and A (finiteness,
  // its eigenvalues: a Hurwitz A needs no stabilisability test). In an SDRE loop Q and R are the
  // same every sample and A is constant for a bilinear model. Keyed on exact equality of the
  // values (a NaN never compares equal), so a changed input is always checked again; costs one
  // comparison and one copy of n^2 + m^2 + n^2 numbers.
  bool cache_validation = true;
  // Lyapunov solves of the Newton steps: Kronecker up to this n, Bartels-Stewart above.
  int kronecker_max_n = 4;
  // Newton-Kleinman from a warm start at n <= kronecker_max_n: reuse the Lyapunov operator
  // factorised at an earlier sample (with its P > 0) while the chord steps it drives contracted
  // at most this fast on the previous solve. The warm start is then certified Hurwitz by
  // Lyapunov's inequality Ac^T P + P Ac < 0 with that P (one 4 x 4 Cholesky instead of a
  // factorisation), and it is corrected by chord steps alone; a slower rate, a failed
  // inequality or a correction that does not lower the residual brings a fresh factorisation
  // back. 0 disables the reuse. On the paper's sweep 0.005 refreshes the operator about every 9
  // samples (the rate is about 6e-4 with an operator of the same sample and grows with its age).
  double max_reused_chord_rate = 0.005;
  // Compute the closed-loop eigenvalues of A - G X. The Schur backend takes them from the stable
  // block of the Hamiltonian's Schur form when it did no refinement step (they are the same
  // eigenvalues, as SLICOT SB02MD reports them); otherwise one eigenvalue computation of an n x n.
  bool compute_closed_loop_eigenvalues = true;
  // Newton-Kleinman: estimate the rcond of the last Kronecker system (Hager's estimator, about
  // ten triangular solves, a fifth of a warm solve at n = 4) and fail an unconverged iteration
  // below LyapunovSettings::min_rcond (a converged X is judged by its residual and closed loop).
  // With false, result.rcond is NaN; the iteration still stops on an exactly singular system, and
  // from a stabilising start every step's closed loop is Hurwitz (Kleinman), so its Lyapunov
  // operator is regular. The Schur backend always estimates rcond(U11).
  bool estimate_rcond = true;
};

// Inputs by reference: a problem is a view of the caller's matrices, never a copy.
struct RiccatiProblem {
  Eigen::Ref<const Eigen::MatrixXd> A;  // n x n
  Eigen::Ref<const Eigen::MatrixXd> B;  // n x m
  Eigen::Ref<const Eigen::MatrixXd> Q;  // n x n, symmetric PSD
  Eigen::Ref<const Eigen::MatrixXd> R;  // m x m, symmetric PD
};

struct RiccatiResult {
  Eigen::MatrixXd X;                         // stabilising solution (NaN unless status == kSuccess)
  Eigen::MatrixXd K;                         // R^{-1} B^T X
  Eigen::VectorXcd closed_loop_eigenvalues;  // of A - B K (empty if not computed)
  // ||R(X)||_1 / (||Q||_1 + 2 ||X A||_1 + ||X G X||_1), R(X) the CARE residual, against the
  // sizes of its own terms (not the bound 2 ||A|| ||X|| + ||G|| ||X||^2, which on a stiff problem
  // is orders above them: solvers/README.md).
  double residual = 0.0;
  int iterations = 0;    // corrections applied: Newton and chord steps (Schur: refinement steps)
  double rcond = 0.0;    // of the final linear solve (Schur: U11; Newton: Kronecker system)
  double seconds = 0.0;  // wall time of solve(), validation included
  RiccatiStatus status = RiccatiStatus::kSuccess;
  bool warm_started = false;  // Newton-Kleinman used the given X0
  std::string detail;         // more words on a failure; empty on success
  bool ok() const { return status == RiccatiStatus::kSuccess; }
};

// Normalised CARE residual of X (symmetric); `work` is resized to n x n if needed.
double care_residual(const Eigen::Ref<const Eigen::MatrixXd>& a,
                     const Eigen::Ref<const Eigen::MatrixXd>& g,
                     const Eigen::Ref<const Eigen::MatrixXd>& q,
                     const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd& residual,
                     Eigen::MatrixXd& work);
// The same with ||Q||_1 already known (a backend's hot path).
double care_residual(const Eigen::Ref<const Eigen::MatrixXd>& a,
                     const Eigen::Ref<const Eigen::MatrixXd>& g,
                     const Eigen::Ref<const Eigen::MatrixXd>& q,
                     const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd& residual,
                     Eigen::MatrixXd& work, double norm_q);

// What solve() hands to a backend: the validated problem and what it derived from it.
struct PreparedCare {
  const RiccatiProblem* problem = nullptr;
  int n = 0, m = 0;
  const Eigen::MatrixXd* G = nullptr;  // B R^{-1} B^T
  double norm_a = 0, norm_q = 0, norm_g = 0;
  const Eigen::MatrixXd* warm_start = nullptr;  // symmetrised, with A - G X0 Hurwitz; else null
  // With a warm start at n <= kronecker_max_n: the Lyapunov operator of A - G X0, already
  // factorised by the Hurwitz test (the first Newton step needs the same one); else null.
  LyapunovSolver* warm_start_lyapunov = nullptr;
  // True when warm_start_lyapunov is an operator reused from an earlier sample (exact for a
  // nearby A - G X, not this one: it can drive chord steps but not an exact Newton step).
  bool warm_start_lyapunov_reused = false;
  const Eigen::LLT<Eigen::MatrixXd>* r_llt = nullptr;  // Cholesky factor of R
};

// The workspace of lyapunov_proves_hurwitz above 4 states (kept, so that it allocates once).
struct HurwitzCertificateWorkspace {
  std::vector<double> m, ac, x_ac;  // n x n, column-major
};

// A proof that A - G X is Hurwitz: X > 0 and (A - G X)^T X + X (A - G X) < 0 by Cholesky, each
// with a margin for the rounding of forming and factoring it (Lyapunov's theorem with V = z^T X z).
// True proves it; false is inconclusive (Q singular, or not Hurwitz). norm_a = ||A||_1,
// norm_g = ||G||_1.
bool lyapunov_proves_hurwitz(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::MatrixXd& g,
                             const Eigen::MatrixXd& x, double norm_a, double norm_g,
                             HurwitzCertificateWorkspace& workspace);

class RiccatiSolver {
 public:
  explicit RiccatiSolver(RiccatiSettings settings) : settings_(settings) {}
  virtual ~RiccatiSolver() = default;
  RiccatiSolver(const RiccatiSolver&) = delete;
  RiccatiSolver& operator=(const RiccatiSolver&) = delete;

  virtual std::string name() const = 0;
  // Whether the backend iterates from a warm start (false: a direct method, for which a warm
  // start only serves as a certificate of stabilisability when that is not known already).
  virtual bool uses_warm_start() const { return true; }
  const RiccatiSettings& settings() const { return settings_; }

  RiccatiResult solve(const RiccatiProblem& problem);
  RiccatiResult solve(const RiccatiProblem& problem,
                      const Eigen::Ref<const Eigen::MatrixXd>& warm_start);
  // Allocation-free form: reuses result's storage; warm_start may be null.
  void solve(const RiccatiProblem& problem, const Eigen::MatrixXd* warm_start,
             RiccatiResult& result);

 protected:
  // Helpers for backends: the residual of X into result.residual, K, closed-loop eigenvalues.
  // If the backend already knows the closed-loop eigenvalues (Schur: the stable eigenvalues of
  // the Hamiltonian), it passes them (real and imaginary parts, n each) to spare a computation.
  // known_residual: the normalised residual of result.X if the backend computed it already with
  // care_residual (NaN: compute it here).
  void finish(const PreparedCare& care, RiccatiResult& result,
              const double* known_eigenvalues_real = nullptr,
              const double* known_eigenvalues_imag = nullptr,
              double known_residual = std::numeric_limits<double>::quiet_NaN());
  RealSchur& eigen_workspace() { return closed_loop_schur_; }
  // Newton-Kleinman: the fastest contraction rate its chord steps measured in this solve (+inf
  // when it needed a fresh factorisation): decides whether the next solve may reuse the operator.
  void note_chord_rate(double rate) { last_chord_rate_ = rate; }

 private:
  // Writes result.X, iterations, rcond and status (and may call finish()).
  virtual void do_solve(const PreparedCare& care, RiccatiResult& result) = 0;
  bool validate(const RiccatiProblem& problem, const Eigen::MatrixXd* warm_start,
                RiccatiResult& result);
  void fail(RiccatiResult& result, RiccatiStatus status, std::string detail) const;
  void remember_a(const Eigen::Ref<const Eigen::MatrixXd>& a, bool hurwitz);
  // Is ac_ Hurwitz? Lyapunov's test for n <= kronecker_max_n (leaves warm_lyapunov_ factorised),
  // else the eigenvalues. False also when the Lyapunov test is inconclusive and so are they.
  bool closed_loop_hurwitz();
  // Lyapunov's inequality for ac_ with the P of an earlier Hurwitz test: -(Ac^T P + P Ac) > 0
  // with a margin for the rounding of forming it, by Cholesky. True proves ac_ Hurwitz.
  bool lyapunov_inequality_holds();
  // residual_ <- Ac^T P + P Ac for ac_ and p_ (work_ holds P Ac).
  void form_lyapunov_sum();
  // result <- kNoConvergence, "the computed X is not stabilising (spectral abscissa ...)".
  void not_stabilising(RiccatiResult& result, double abscissa) const;
  // closed_loop_hints_ <- the eigenvalues in closed_loop_schur_.
  void remember_closed_loop_eigenvalues();

  RiccatiSettings settings_;
  // Workspace of solve() (sized on the first call for an (n, m)).
  Eigen::MatrixXd g_, rinv_bt_, warm_, ac_, work_, residual_, identity_, p_;
  Eigen::LLT<Eigen::MatrixXd> p_llt_;
  HurwitzCertificateWorkspace certificate_;
  LyapunovSolver warm_lyapunov_;
  bool warm_lyapunov_ready_ = false;
  // warm_lyapunov_ and p_ hold a factorised operator and its P > 0 from an earlier Hurwitz test,
  // of p_'s size (settings.max_reused_chord_rate).
  bool operator_reusable_ = false, operator_reused_ = false;
  double last_chord_rate_ = std::numeric_limits<double>::infinity();
  Eigen::LLT<Eigen::MatrixXd> r_llt_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> q_eigen_;  // Q's eigenvalues: is it PSD?
  // Cache of the last validated inputs (settings.cache_validation).
  Eigen::MatrixXd q_seen_, r_seen_, a_seen_;
  bool qr_seen_ = false, a_seen_valid_ = false, a_hurwitz_ = false;
  double norm_q_seen_ = 0.0, norm_a_seen_ = 0.0;
  RealSchur closed_loop_schur_;
  // The closed-loop eigenvalues finish() computed last, as shift hints for the next warm-started
  // solve: at a 1 kHz sample they move little, and each deflates in one or two QR sweeps.
  RealSchur::ShiftPairs closed_loop_hints_;
  StabilisabilityTest stabilisability_;
};

// The backends the registry knows, in registry order: "schur", "newton-kleinman", "ipopt-lmi".
std::vector<std::string> riccati_solver_names();
// Whether the backend of that name runs in a plugin (solvers/plugin.hpp): "ipopt-lmi". False for
// an unknown name, which make_riccati_solver() refuses.
bool riccati_solver_uses_plugin(std::string_view name);
// Throws std::invalid_argument for an unknown name, listing the known ones.
std::unique_ptr<RiccatiSolver> make_riccati_solver(std::string_view name,
                                                   RiccatiSettings settings = {});

}  // namespace sdre
