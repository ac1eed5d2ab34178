#include "core/sdlr_model.hpp"

namespace sdre {

Eigen::MatrixXd SdlrModel::A(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::MatrixXd a(state_size(), state_size());
  state_matrix(x, a);
  return a;
}

Eigen::MatrixXd SdlrModel::B(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::MatrixXd b(state_size(), input_size());
  input_matrix(x, b);
  return b;
}

}  // namespace sdre
