// `sdre model ARM.yaml [--json]`: the operating point (eq. 31) and the bilinear model (eq. 37).
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>

#include "core/bilinear_model.hpp"
#include "experiments/arm_file.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/json_io.hpp"

namespace sdre::cli {

namespace {

struct ModelOptions {
  std::string arm_path;
  bool json = false;
};

void print_readable(const ArmFile& file, const ArmModel& arm, const OperatingPoint& op,
                    const BilinearModel& model) {
  const Eigen::IOFormat fmt(6, 0, "  ", "\n", "    [", "]");
  std::cout << "arm '" << file.name << "' (" << file.path << "): " << arm.joints() << " joints, "
            << arm.tendons() << " tendons\n\n";
  std::cout << "operating point (eq. 31)\n";
  std::cout << "  q_o      [deg]  " << (op.q * 180.0 / std::numbers::pi).transpose() << "\n";
  std::cout << "  theta_o  [rad]  " << op.theta.transpose() << "\n";
  std::cout << "  l_o      [mm]   " << (op.elongation * 1e3).transpose() << "\n";
  std::cout << "  f_t(l_o) [N]    " << op.tension.transpose() << "\n";
  std::cout << "  f_t'(l_o)[N/m]  " << op.stiffness.transpose() << "\n";
  const auto& nst = arm.nst().settings();
  const bool inside =
      (op.elongation.array() >= nst.fit_min).all() && (op.elongation.array() <= nst.fit_max).all();
  std::cout << "  NST fitted range [" << nst.fit_min * 1e3 << ", " << nst.fit_max * 1e3
            << "] mm: l_o " << (inside ? "inside" : "OUTSIDE") << "\n\n";
  std::cout
      << "bilinear model x' = A x + (E + sum_i F_i x_i) u (eq. 37), x = [dq; dq'], u = dtheta\n";
  std::cout << "A =\n" << model.a().format(fmt) << "\n";
  std::cout << "E =\n" << model.e().format(fmt) << "\n";
  const std::vector<bool> depends = model.state_dependence();
  for (std::size_t i = 0; i < model.f().size(); ++i) {
    if (depends[i])
      std::cout << "F_" << i + 1 << " (multiplies x_" << i + 1 << ") =\n"
                << model.f()[i].format(fmt) << "\n";
  }
  std::cout << "(F_i = 0 for the other states)\n";
}

void run_model(const ModelOptions& options) {
  const ArmFile file = load_arm_file(options.arm_path);
  const ArmModel arm(file.parameters);
  const OperatingPoint op = solve_file_operating_point(file, arm);
  const BilinearModel model = bilinear_approximation(arm, op);
  if (!options.json) {
    print_readable(file, arm, op, model);
    return;
  }
  nlohmann::json f = nlohmann::json::array();
  for (const auto& fi : model.f()) f.push_back(matrix_to_json(fi));
  const ArmParameters& p = arm.parameters();
  const NstCurveSettings& nst = arm.nst().settings();
  // The tendons' kinematics (eq. 18: l = J_t q + R_a theta) and the NST curve, so that a program
  // reading this file can give the elongations and tensions of any state and motor angles.
  const nlohmann::json tendons = {{"jacobian", matrix_to_json(p.tendon_jacobian)},
                                  {"motor_pulley_radii", vector_to_json(p.motor_pulley_radii)},
                                  {"nst",
                                   {{"coefficients", nst.coefficients},
                                    {"fitted_range", {nst.fit_min, nst.fit_max}},
                                    {"out_of_range", to_string(nst.policy)}}}};
  const nlohmann::json out = {{"arm", file.name},
                              {"operating_point",
                               {{"q", vector_to_json(op.q)},
                                {"theta", vector_to_json(op.theta)},
                                {"l", vector_to_json(op.elongation)},
                                {"tension", vector_to_json(op.tension)},
                                {"stiffness", vector_to_json(op.stiffness)}}},
                              {"A", matrix_to_json(model.a())},
                              {"E", matrix_to_json(model.e())},
                              {"F", f},
                              {"tendons", tendons}};
  std::cout << out.dump(2) << "\n";
}

}  // namespace

void add_model_command(CLI::App& app) {
  auto options = std::make_shared<ModelOptions>();
  CLI::App* cmd =
      app.add_subcommand("model", "Print the operating point and the bilinear model of an arm");
  cmd->add_option("arm", options->arm_path, "Arm file (YAML), e.g. data/arms/nakayama2015.yaml")
      ->required();
  cmd->add_flag("--json", options->json, "Print JSON instead of text");
  cmd->callback([options] { run_model(*options); });
}

}  // namespace sdre::cli
