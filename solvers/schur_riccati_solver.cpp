// The Schur backend: Laub's method with norm scaling and symplectic balancing, then up to
// settings.refinement_steps Newton steps when the residual is above settings.refinement_threshold
// (kept only if they lower it). A warm start is not used (a direct method), but a stabilising one
// spares the PBH test.
#include <limits>

#include "solvers/care_engines.hpp"
#include "solvers/riccati_backends.hpp"

namespace sdre {
namespace {

class SchurRiccatiSolver final : public RiccatiSolver {
 public:
  using RiccatiSolver::RiccatiSolver;
  std::string name() const override { return "schur"; }
  bool uses_warm_start() const override { return false; }

 private:
  void do_solve(const PreparedCare& care, RiccatiResult& result) override {
    const RiccatiSettings& s = settings();
    result.status = schur_.solve(care, s, result.X, result.rcond, result.detail);
    if (result.status != RiccatiStatus::kSuccess) return;
    // The refinement's NewtonOutcome::residual is that of the X it returns: finish() need not
    // evaluate it again.
    double residual = std::numeric_limits<double>::quiet_NaN();
    if (s.refinement_steps > 0) {
      const detail::NewtonOutcome refined =
          newton_.iterate(care, s, result.X, s.refinement_steps, s.refinement_threshold);
      result.iterations = refined.iterations;
      residual = refined.residual;
    }
    if (result.iterations == 0) {
      // X is the one of the stable invariant subspace: its closed loop has the stable eigenvalues.
      finish(care, result, schur_.hamiltonian_schur().eigenvalues_real().data(),
             schur_.hamiltonian_schur().eigenvalues_imag().data(), residual);
    } else {
      finish(care, result, nullptr, nullptr, residual);
    }
  }
  detail::SchurCare schur_;
  detail::NewtonCare newton_;
};

}  // namespace

namespace detail {
std::unique_ptr<RiccatiSolver> make_schur_riccati_solver(const RiccatiSettings& settings) {
  return std::make_unique<SchurRiccatiSolver>(settings);
}
}  // namespace detail
}  // namespace sdre
