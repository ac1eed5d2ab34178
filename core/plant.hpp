#pragma once
// Plants: the systems a controller acts on, as ODE right-hand sides x' = f(x, u) with the input
// held over a sample (zero-order hold). Coordinates are those of the bilinear model: x = [Δq; Δq']
// about the operating point, u = Δθ, so the same controller drives any of them and the plant is
// an experiment's choice:
//   nonlinear — the arm itself, eq. (22), with the NST curve, slack and its range policy;
//   bilinear  — the model of eq. (37);
//   linear    — A x + E u (eq. 37 without F).
#include <Eigen/Core>
#include <memory>
#include <string>

#include "core/arm_model.hpp"
#include "core/bilinear_model.hpp"
#include "core/operating_point.hpp"

namespace sdre {

// Scratch storage for a plant's rhs (the model/workspace split of DESIGN.md): the plant is
// constant and may be shared between threads, a workspace belongs to one user at a time. Made by
// Plant::make_workspace(); what it holds between calls means nothing.
class PlantWorkspace {
 public:
  virtual ~PlantWorkspace() = default;
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual std::string name() const = 0;
  virtual int state_size() const = 0;
  virtual int input_size() const = 0;
  // Scratch for rhs(), sized for this plant: rhs() with it allocates nothing. The default, for
  // plants that need none, holds nothing.
  virtual std::unique_ptr<PlantWorkspace> make_workspace() const;
  // x' = f(x, u), with the scratch of `workspace`, made by this plant's make_workspace() (a plant
  // that uses its scratch throws std::invalid_argument for a workspace of another kind).
  virtual void rhs(const Eigen::Ref<const Eigen::VectorXd>& x,
                   const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> xdot,
                   PlantWorkspace& workspace) const = 0;
  // The same with a workspace made for this call: for calls off the sample loop.
  void rhs(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
           Eigen::Ref<Eigen::VectorXd> xdot) const;
  // ∂f/∂x, where the plant has it in closed form (else integrators difference the rhs).
  virtual bool has_jacobian() const { return false; }
  virtual void jacobian(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u,
                        Eigen::Ref<Eigen::MatrixXd> j) const;
  // Plants that are affine in x while the input is held, x' = M(u) x + c(u), can be stepped
  // exactly over a sample (solvers/hold_propagator.hpp), from M and c alone: rhs(x, u) must be
  // M(u) x + c(u) and jacobian(x, u) must be M(u), so that the exact step and CVODE integrate the
  // same plant.
  virtual bool affine_under_hold() const { return false; }
  virtual void hold_dynamics(const Eigen::Ref<const Eigen::VectorXd>& u,
                             Eigen::Ref<Eigen::MatrixXd> m, Eigen::Ref<Eigen::VectorXd> c) const;
  // Functions whose zero crossings are the surfaces where f is not smooth (tendon kinks).
  virtual int switching_count() const { return 0; }
  virtual void switching(const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u,
                         Eigen::Ref<Eigen::VectorXd> g) const;
};

class NonlinearArmPlant final : public Plant {
 public:
  NonlinearArmPlant(ArmModel arm, OperatingPoint op, bool with_coriolis = true);
  std::string name() const override { return "nonlinear"; }
  int state_size() const override { return 2 * arm_.joints(); }
  int input_size() const override { return arm_.tendons(); }
  // An ArmDynamicsWorkspace, sized by one evaluation at the operating point.
  std::unique_ptr<PlantWorkspace> make_workspace() const override;
  using Plant::rhs;
  void rhs(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
           Eigen::Ref<Eigen::VectorXd> xdot, PlantWorkspace& workspace) const override;
  // g_{i,k} = l_i − kink_k for every tendon i and every kink of the NST curve.
  int switching_count() const override;
  void switching(const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> g) const override;

  const ArmModel& arm() const { return arm_; }
  const OperatingPoint& operating_point() const { return op_; }
  bool with_coriolis() const { return with_coriolis_; }

 private:
  ArmModel arm_;
  OperatingPoint op_;
  bool with_coriolis_;
};

class BilinearPlant final : public Plant {
 public:
  // `linear = true` drops F: x' = A x + E u.
  BilinearPlant(BilinearModel model, bool linear = false);
  std::string name() const override { return linear_ ? "linear" : "bilinear"; }
  int state_size() const override { return model_.state_size(); }
  int input_size() const override { return model_.input_size(); }
  // M(u) and c(u) of the last input seen, formed again when u changes.
  std::unique_ptr<PlantWorkspace> make_workspace() const override;
  using Plant::rhs;
  // M(u) x + c(u) (hold_dynamics), which is eq. (37) rearranged: A x + E u + Σ x_i F_i u.
  void rhs(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
           Eigen::Ref<Eigen::VectorXd> xdot, PlantWorkspace& workspace) const override;
  bool has_jacobian() const override { return true; }
  // ∂/∂x of A x + B(x) u: A + [F_1 u, …, F_n u].
  void jacobian(const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u,
                Eigen::Ref<Eigen::MatrixXd> j) const override;

  // With u held: M = A + [F_1 u, …, F_n u] (A alone for the linear plant), c = E u.
  bool affine_under_hold() const override { return true; }
  void hold_dynamics(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::MatrixXd> m,
                     Eigen::Ref<Eigen::VectorXd> c) const override;

 private:
  // ∂f/∂x, which does not depend on x.
  void state_jacobian(const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::MatrixXd> j) const;
  BilinearModel model_;
  bool linear_;
};

}  // namespace sdre
