// The Newton-Kleinman backend: Kleinman's iteration in step form with the exact line search of
// Benner & Byers (1998), each step one Lyapunov solve, followed by chord steps on the same
// factorisation while they contract fast. Started from the warm start when A - G X0 is Hurwitz
// (checked by solve(), with a Lyapunov operator reused from an earlier sample when it still
// drives fast chord steps), otherwise from the Schur solution.
#include <cmath>
#include <string>

#include "solvers/care_engines.hpp"
#include "solvers/riccati_backends.hpp"

namespace sdre {
namespace {

class NewtonKleinmanRiccatiSolver final : public RiccatiSolver {
 public:
  using RiccatiSolver::RiccatiSolver;
  std::string name() const override { return "newton-kleinman"; }

 private:
  void do_solve(const PreparedCare& care, RiccatiResult& result) override {
    const RiccatiSettings& s = settings();
    if (care.warm_start != nullptr) {
      result.X = *care.warm_start;
      result.warm_started = true;
    } else {
      double schur_rcond = 0.0;
      result.status = schur_.solve(care, s, result.X, schur_rcond, result.detail);
      if (result.status != RiccatiStatus::kSuccess) return;
      result.rcond = schur_rcond;
    }
    const detail::NewtonOutcome out = newton_.iterate(
        care, s, result.X, s.max_iterations, s.residual_tolerance,
        /*require_small_step=*/result.warm_started,
        result.warm_started ? care.warm_start_lyapunov : nullptr, care.warm_start_lyapunov_reused);
    note_chord_rate(out.chord_rate);
    result.iterations = out.iterations;
    if (out.iterations > 0) result.rcond = out.rcond;
    if (out.status != RiccatiStatus::kSuccess) {
      result.status = out.status;
      result.detail = out.singular_operator
                          ? "the iteration stopped unconverged on a Lyapunov operator singular to "
                            "working precision (rcond " +
                                std::to_string(out.rcond) + ")"
                          : "a Lyapunov solve of the Newton step failed (singular closed loop)";
      return;
    }
    if (!out.converged && out.iterations >= s.max_iterations) {
      result.status = RiccatiStatus::kNoConvergence;
      result.detail = "no convergence in " + std::to_string(s.max_iterations) +
                      " Newton steps (normalised residual " + std::to_string(out.residual) + ")";
      return;
    }
    finish(care, result, nullptr, nullptr, out.residual);
  }
  detail::SchurCare schur_;
  detail::NewtonCare newton_;
};

}  // namespace

namespace detail {
std::unique_ptr<RiccatiSolver> make_newton_kleinman_riccati_solver(
    const RiccatiSettings& settings) {
  return std::make_unique<NewtonKleinmanRiccatiSolver>(settings);
}
}  // namespace detail
}  // namespace sdre
