#include "core/plant.hpp"

#include <limits>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <utility>

namespace sdre {

namespace {

// NonlinearArmPlant's scratch: the arm's, and q = q_o + Δq and θ = θ_o + u.
class NonlinearArmWorkspace final : public PlantWorkspace {
 public:
  ArmDynamicsWorkspace arm;
  Eigen::VectorXd q, theta;
};

// BilinearPlant's scratch: M(u) and c(u) of the last input it was called with. Under a
// zero-order hold every evaluation of an interval has the same u, so x' = M x + c costs one
// product, not the 2 + n of A x + E u + Σ x_i F_i u.
class BilinearWorkspace final : public PlantWorkspace {
 public:
  Eigen::VectorXd u;  // NaN until the first call: equal to no input
  Eigen::MatrixXd m;
  Eigen::VectorXd c;
};

// The workspace as the Workspace type `plant` made: a type test and a static_cast rather than a
// dynamic_cast (a call into the C++ runtime) on a path CVODE takes tens of thousands of times a
// second.
template <class Workspace>
Workspace& workspace_of(PlantWorkspace& workspace, const char* plant) {
  if (typeid(workspace) != typeid(Workspace)) {
    throw std::invalid_argument(std::string(plant) +
                                "::rhs: the workspace was made by another plant");
  }
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-static-cast-downcast): its type was tested above
  return static_cast<Workspace&>(workspace);
}

}  // namespace

std::unique_ptr<PlantWorkspace> Plant::make_workspace() const {
  return std::make_unique<PlantWorkspace>();
}

void Plant::rhs(const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u,
                Eigen::Ref<Eigen::VectorXd> xdot) const {
  const std::unique_ptr<PlantWorkspace> workspace = make_workspace();
  rhs(x, u, xdot, *workspace);
}

void Plant::jacobian(const Eigen::Ref<const Eigen::VectorXd>&,
                     const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::MatrixXd>) const {
  throw std::logic_error("plant '" + name() + "' has no closed-form Jacobian");
}

void Plant::hold_dynamics(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::MatrixXd>,
                          Eigen::Ref<Eigen::VectorXd>) const {
  throw std::logic_error("plant '" + name() + "' is not affine in the state under a held input");
}

void Plant::switching(const Eigen::Ref<const Eigen::VectorXd>&,
                      const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>) const {
}

NonlinearArmPlant::NonlinearArmPlant(ArmModel arm, OperatingPoint op, bool with_coriolis)
    : arm_(std::move(arm)), op_(std::move(op)), with_coriolis_(with_coriolis) {}

std::unique_ptr<PlantWorkspace> NonlinearArmPlant::make_workspace() const {
  auto workspace = std::make_unique<NonlinearArmWorkspace>();
  workspace->q = op_.q;
  workspace->theta = op_.theta;
  Eigen::VectorXd qddot(arm_.joints());
  // Every term on (h too, whatever with_coriolis_ is), so that every scratch vector has its size.
  arm_.joint_acceleration(workspace->q, Eigen::VectorXd::Zero(arm_.joints()), workspace->theta,
                          true, workspace->arm, qddot);
  return workspace;
}

void NonlinearArmPlant::rhs(const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& u,
                            Eigen::Ref<Eigen::VectorXd> xdot, PlantWorkspace& workspace) const {
  auto& w = workspace_of<NonlinearArmWorkspace>(workspace, "NonlinearArmPlant");
  const int n = arm_.joints();
  w.q = op_.q + x.head(n);
  w.theta = op_.theta + u;
  xdot.head(n) = x.tail(n);
  arm_.joint_acceleration(w.q, x.tail(n), w.theta, with_coriolis_, w.arm, xdot.tail(n));
}

int NonlinearArmPlant::switching_count() const {
  return arm_.tendons() * static_cast<int>(arm_.nst().kinks().size());
}

void NonlinearArmPlant::switching(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  const Eigen::Ref<const Eigen::VectorXd>& u,
                                  Eigen::Ref<Eigen::VectorXd> g) const {
  const auto& p = arm_.parameters();
  const std::vector<double>& kinks = arm_.nst().kinks();
  const int n = arm_.joints();
  int index = 0;
  for (int i = 0; i < arm_.tendons(); ++i) {
    const double l = op_.elongation[i] + p.tendon_jacobian.row(i).dot(x.head(n)) +
                     p.motor_pulley_radii[i] * u[i];
    for (double kink : kinks) g[index++] = l - kink;
  }
}

BilinearPlant::BilinearPlant(BilinearModel model, bool linear)
    : model_(std::move(model)), linear_(linear) {}

std::unique_ptr<PlantWorkspace> BilinearPlant::make_workspace() const {
  auto workspace = std::make_unique<BilinearWorkspace>();
  workspace->u.setConstant(input_size(), std::numeric_limits<double>::quiet_NaN());
  workspace->m.resize(state_size(), state_size());
  workspace->c.resize(state_size());
  return workspace;
}

void BilinearPlant::rhs(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u,
                        Eigen::Ref<Eigen::VectorXd> xdot, PlantWorkspace& workspace) const {
  auto& w = workspace_of<BilinearWorkspace>(workspace, "BilinearPlant");
  if (w.u != u) {  // a new held input: M and c once, for the whole interval
    w.u = u;
    hold_dynamics(u, w.m, w.c);
  }
  xdot = w.c;
  xdot.noalias() += w.m * x;
}

void BilinearPlant::jacobian(const Eigen::Ref<const Eigen::VectorXd>&,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             Eigen::Ref<Eigen::MatrixXd> j) const {
  state_jacobian(u, j);
}

void BilinearPlant::state_jacobian(const Eigen::Ref<const Eigen::VectorXd>& u,
                                   Eigen::Ref<Eigen::MatrixXd> j) const {
  j = model_.a();
  if (linear_) return;
  for (const int i : model_.dependent_states())  // the other columns are A's: their F_i are zero
    j.col(i).noalias() += model_.f()[static_cast<std::size_t>(i)] * u;
}

}  // namespace sdre

namespace sdre {

void BilinearPlant::hold_dynamics(const Eigen::Ref<const Eigen::VectorXd>& u,
                                  Eigen::Ref<Eigen::MatrixXd> m,
                                  Eigen::Ref<Eigen::VectorXd> c) const {
  state_jacobian(u, m);
  c.noalias() = model_.e() * u;
}

}  // namespace sdre
