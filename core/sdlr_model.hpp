#pragma once
// State-dependent linear representation (SDLR), eq. (1):  x' = A(x) x + B(x) u.
// The SDRE controller needs A(x) and B(x); the stability certificate also needs their
// derivatives along a direction, Σ_i v_i ∂A/∂x_i and Σ_i v_i ∂B/∂x_i, so that
// Ẋ = dX/dt along the motion is exact and needs no finite differences.
// Matrices are written into caller-owned storage so that a 1 kHz loop allocates nothing.
#include <Eigen/Core>
#include <vector>

namespace sdre {

class SdlrModel {
 public:
  virtual ~SdlrModel() = default;

  virtual int state_size() const = 0;  // n
  virtual int input_size() const = 0;  // m

  // A(x) into a (n×n) and B(x) into b (n×m).
  virtual void state_matrix(const Eigen::Ref<const Eigen::VectorXd>& x,
                            Eigen::Ref<Eigen::MatrixXd> a) const = 0;
  virtual void input_matrix(const Eigen::Ref<const Eigen::VectorXd>& x,
                            Eigen::Ref<Eigen::MatrixXd> b) const = 0;
  // Σ_i v_i ∂A/∂x_i (x) into da, Σ_i v_i ∂B/∂x_i (x) into db.
  virtual void state_matrix_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                       const Eigen::Ref<const Eigen::VectorXd>& v,
                                       Eigen::Ref<Eigen::MatrixXd> da) const = 0;
  virtual void input_matrix_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                       const Eigen::Ref<const Eigen::VectorXd>& v,
                                       Eigen::Ref<Eigen::MatrixXd> db) const = 0;
  // depends[i] is false when neither A nor B depends on x_i anywhere (then X(x) does not either).
  virtual std::vector<bool> state_dependence() const = 0;

  // Allocating conveniences for tests, tools and reports.
  Eigen::MatrixXd A(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Eigen::MatrixXd B(const Eigen::Ref<const Eigen::VectorXd>& x) const;
};

}  // namespace sdre
