#pragma once
// Exact propagation of a system that is affine in the state over one hold interval,
//   x' = M x + c  on [0, T]  ⇒  x(T) = e^{MT} x(0) + (∫₀ᵀ e^{Ms} ds) c,
// from one matrix exponential of the augmented matrix [[M, c], [0, 0]] T (scaling and squaring
// with a Padé approximant, Higham 2005, via Eigen's MatrixFunctions, after an exact balancing by
// powers of 2 where that lowers the matrix's 1-norm: fewer squarings). Under a zero-order hold the
// bilinear and linear plants are exactly of this form on every sample interval (u is constant, so
// x' = (A + [F_1 u … F_n u]) x + E u), which makes this an exact discretisation of those plants —
// an alternative to CVODE for them, and an independent check of it. Not for the nonlinear arm.
#include <Eigen/Core>

namespace sdre {

class HoldPropagator {
 public:
  explicit HoldPropagator(int state_size);
  // x ← x(T) for x' = M x + c. Throws std::invalid_argument on sizes or T ≤ 0.
  void advance(const Eigen::Ref<const Eigen::MatrixXd>& m,
               const Eigen::Ref<const Eigen::VectorXd>& c, double t, Eigen::Ref<Eigen::VectorXd> x);

 private:
  int n_;
  Eigen::MatrixXd augmented_, exponential_;
  Eigen::VectorXd next_;
};

}  // namespace sdre
