#pragma once
// Exact propagation of a system that is affine in the state over one hold interval,
//   x' = M x + c  on [0, T]  ⇒  x(T) = e^{MT} x(0) + (∫₀ᵀ e^{Ms} ds) c,
// from the exponential of the augmented matrix G = [[M, c], [0, 0]] T: [x(T); 1] = e^G [x(0); 1]
// (after an exact balancing of G by powers of 2 where that lowers its 1-norm, the Taylor series
// applied to the vector, summed to rounding level, where the balanced norm is at most 2; else
// Eigen's Padé approximant with scaling and squaring). Under a zero-order hold the bilinear and
// linear plants are exactly of this form on every sample interval (u is constant, so
// x' = (A + [F_1 u … F_n u]) x + E u), which makes this an exact discretisation of those plants —
// an alternative to CVODE for them, and an independent check of it. Not for the nonlinear arm.
#include <Eigen/Core>

namespace sdre {

class HoldPropagator {
 public:
  explicit HoldPropagator(int state_size);
  // x ← x(T) for x' = M x + c. Throws std::invalid_argument on sizes or T ≤ 0. The balancing
  // starts from the previous call's, so the last bits of x(T) can depend on the matrices of the
  // calls before (deterministically: the same sequence of calls gives the same results).
  void advance(const Eigen::Ref<const Eigen::MatrixXd>& m,
               const Eigen::Ref<const Eigen::VectorXd>& c, double t, Eigen::Ref<Eigen::VectorXd> x);

 private:
  int n_;
  Eigen::MatrixXd augmented_;
  Eigen::VectorXd scale_;            // D of the last balancing
  Eigen::VectorXd augmented_state_;  // [x; 1]
};

}  // namespace sdre
