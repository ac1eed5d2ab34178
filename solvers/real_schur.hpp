#pragma once
// Real Schur factorisation M = U T U^T of a small dense matrix, with the 2x2 blocks of complex
// pairs in LAPACK's standardised form (equal diagonal, off-diagonals of opposite sign), and the
// reordering of the stable eigenvalues to the leading block (what LAPACK dtrsen does, by the
// same direct swaps: detail/schur_swap).
//
// Why not Eigen::RealSchur: it does not reorder, does not standardise its 2x2 blocks and, for
// the 4..8-sized matrices of an SDRE loop, spends most of its time in expression overhead. The
// kernel here is the Householder Hessenberg reduction followed by the Francis double-shift QR
// iteration (Wilkinson & Reinsch, EISPACK orthes/hqr2) on raw column-major storage, with LAPACK's
// dlanv2 (ported) for the 2x2 blocks. Eigenvalues-only calls restrict the updates to the active
// window and skip U. After the first call for a given size nothing is allocated.
#include <Eigen/Core>
#include <vector>

namespace sdre {

class RealSchur {
 public:
  RealSchur() = default;
  explicit RealSchur(int n) { resize(n); }
  void resize(int n);

  // Approximate eigenvalues offered to the QR iteration as double shifts (from the structure of
  // M: detail/hamiltonian_shifts). Pair k is (values(2k), values(2k + 1)): complex conjugates or
  // two real numbers. The first `leading` pairs are offered until `leading_deflations`
  // eigenvalues have deflated, the others after that. Eigenvalues deflate at the bottom of T
  // first, so this decides which ones end up there: for a Hamiltonian the unstable ones, so that
  // the stable ones lead without reordering.
  struct ShiftPairs {
    Eigen::VectorXcd values;
    int count = 0;
    int leading = 0;
    int leading_deflations = 0;
  };
  // The sweeps a hint gets after each deflation before the Francis shifts take over: an accurate
  // hint deflates in one or two, a poor one then costs no more than that.
  static constexpr int kHintedSweeps = 2;

  // Factorises M (square, finite). With compute_u = false only the eigenvalues (and a T that is
  // similar to M only on its diagonal blocks) are computed. With hints, each of the first
  // kHintedSweeps sweeps after a deflation uses, of the hints of the current group whose
  // eigenvalues have not deflated yet, the pair closest to the eigenvalues of the active block's
  // trailing 2x2, instead of those eigenvalues themselves. The result is a Schur factorisation
  // either way: hints change how fast it is found and in which order the eigenvalues appear.
  // Returns false if the QR iteration did not converge within max_iterations_per_eigenvalue * n
  // sweeps (T, U, eigenvalues then invalid).
  bool compute(const Eigen::Ref<const Eigen::MatrixXd>& m, bool compute_u = true,
               const ShiftPairs* hints = nullptr);
  // The same for an M that is already upper Hessenberg (entries below the subdiagonal are taken
  // as zero): the QR iteration alone.
  bool compute_hessenberg(const Eigen::Ref<const Eigen::MatrixXd>& m, bool compute_u = true,
                          const ShiftPairs* hints = nullptr);

  // Reorders T (and U) so that the eigenvalues with negative real part lead, and updates the
  // eigenvalues to the new order. Requires a previous successful compute(m, true). Returns the
  // number of eigenvalues in the leading block, or -1 if two blocks could not be swapped stably
  // (eigenvalues too close: the reordering is ill-conditioned); T and U are then still a Schur
  // factorisation, partly reordered.
  int reorder_stable_first();

  int size() const { return n_; }
  const Eigen::MatrixXd& t() const { return t_; }
  const Eigen::MatrixXd& u() const { return u_; }
  // Eigenvalues in the order of the diagonal blocks of T.
  const Eigen::VectorXd& eigenvalues_real() const { return wr_; }
  const Eigen::VectorXd& eigenvalues_imag() const { return wi_; }
  // Largest real part (the spectral abscissa); -inf for n = 0.
  double spectral_abscissa() const;
  // Sweeps of the last compute.
  int sweeps() const { return sweeps_; }

  int max_iterations_per_eigenvalue = 40;  // LAPACK dlahqr uses 30 per eigenvalue (ITMAX)

 private:
  // Checks m square, sizes the workspaces and copies it into T.
  void load(const Eigen::Ref<const Eigen::MatrixXd>& m);
  template <int kN>
  void hessenberg(bool compute_u);
  bool francis_qr(bool compute_u, const ShiftPairs* hints);
  bool hinted_shift(const ShiftPairs& hints, int deflated, const double* t, int ld, double exshift,
                    double& x, double& y, double& w) const;
  void mark_found(const ShiftPairs& hints, double re, double im);
  int n_ = -1;
  int sweeps_ = 0;
  Eigen::MatrixXd t_, u_;
  Eigen::VectorXd wr_, wi_, ort_, row_sums_;  // row_sums_: the Hessenberg reduction's H u
  std::vector<char> hint_pending_;            // per hint value: its eigenvalue has not deflated yet
};

}  // namespace sdre
