#include "experiments/arm_file.hpp"

#include <numbers>
#include <stdexcept>

#include "experiments/yaml_reader.hpp"

namespace sdre {

namespace {

MassMatrixForm mass_matrix_form(const YamlValue& value) {
  const std::string name = value.as_string();
  if (name == "planar-serial") return MassMatrixForm::kPlanarSerial;
  if (name == "nakayama2015-as-printed") return MassMatrixForm::kNakayama2015AsPrinted;
  value.fail("'planar-serial' or 'nakayama2015-as-printed'");
}

// An angle vector given as `<key>_deg` (degrees) or `<key>` (radians), exactly one of them.
Eigen::VectorXd angles(const YamlValue& map, const std::string& key, Eigen::Index size) {
  const bool deg = map.has(key + "_deg");
  if (deg == map.has(key)) {
    throw std::invalid_argument(map.where() + ": give exactly one of '" + key + "' [rad] and '" +
                                key + "_deg' [deg]");
  }
  const YamlValue value = map.required(deg ? key + "_deg" : key);
  const std::vector<double> v = value.as_vector();
  if (static_cast<Eigen::Index>(v.size()) != size) {
    value.fail("a list of " + std::to_string(size) + " angles (one per joint)");
  }
  Eigen::VectorXd out = Eigen::Map<const Eigen::VectorXd>(v.data(), size);
  return deg ? Eigen::VectorXd(out * (std::numbers::pi / 180.0)) : out;
}

// Re-throws a model validation error with `where` (the file, and a line where one is known) in
// front.
template <class Build>
auto with_file(const std::string& where, Build build) {
  try {
    return build();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
}

}  // namespace

OperatingPoint solve_file_operating_point(const ArmFile& file, const ArmModel& arm) {
  return with_file(file.path, [&] { return solve_operating_point(arm, file.operating_point); });
}

ArmFile load_arm_file(const std::string& path) {
  return parse_arm_file(read_input_file(path), path);
}

ArmFile parse_arm_file(const std::string& text, const std::string& path) {
  const YamlValue root = parse_yaml_string(text, path);
  root.allow_only(
      {"name", "links", "mass_matrix", "damping", "gravity", "tendons", "nst", "operating_point"});
  ArmFile arm;
  arm.path = path;
  arm.name = root.required("name").as_string();
  ArmParameters& p = arm.parameters;

  const YamlValue links = root.required("links");
  if (links.size() == 0) links.fail("a non-empty list of links");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const YamlValue link = links[i];
    link.allow_only({"length", "com", "mass", "inertia"});
    p.links.push_back({link.required("length").as_positive(), link.required("com").as_nonnegative(),
                       link.required("mass").as_positive(),
                       link.required("inertia").as_nonnegative()});
  }
  const auto n = static_cast<Eigen::Index>(p.links.size());
  if (const auto form = root.optional("mass_matrix")) p.mass_matrix = mass_matrix_form(*form);

  const YamlValue damping = root.required("damping");
  if (damping.is_sequence() && damping.size() > 0 && damping[0].is_sequence()) {
    p.damping = damping.as_matrix();
    if (p.damping.rows() != n || p.damping.cols() != n) {
      damping.fail("a list of " + std::to_string(n) + " numbers (diagonal) or an " +
                   std::to_string(n) + "×" + std::to_string(n) + " matrix");
    }
  } else {
    p.damping = damping.as_vector_or_scalar(n).asDiagonal();
  }
  if (const auto gravity = root.optional("gravity")) {
    // A vector in the base frame: a scalar copied into both components would tilt it by 45°.
    const std::vector<double> g = gravity->as_vector();
    if (g.size() != 2) gravity->fail("[g_x, g_y] in m/s² (the base frame), e.g. [0, -9.81]");
    p.gravity = Eigen::Vector2d(g[0], g[1]);
  }

  const YamlValue tendons = root.required("tendons");
  tendons.allow_only({"jacobian", "jacobian_scale", "motor_pulley_radius"});
  const YamlValue jacobian = tendons.required("jacobian");
  p.tendon_jacobian = jacobian.as_matrix();
  if (p.tendon_jacobian.cols() != n) {
    jacobian.fail("one row per tendon with " + std::to_string(n) + " entries (one per joint)");
  }
  if (const auto scale = tendons.optional("jacobian_scale")) {
    p.tendon_jacobian *= scale->as_positive();
  }
  p.motor_pulley_radii =
      tendons.required("motor_pulley_radius").as_vector_or_scalar(p.tendon_jacobian.rows());

  const YamlValue nst = root.required("nst");
  nst.allow_only({"coefficients", "fitted_range", "out_of_range"});
  p.nst.coefficients = nst.required("coefficients").as_vector();
  const YamlValue range = nst.required("fitted_range");
  const std::vector<double> bounds = range.as_vector();
  if (bounds.size() != 2) range.fail("[min, max] in metres");
  p.nst.fit_min = bounds[0];
  p.nst.fit_max = bounds[1];
  if (const auto policy = nst.optional("out_of_range")) {
    p.nst.policy = with_file(policy->where(),
                             [&] { return out_of_range_policy_from_string(policy->as_string()); });
  }

  const YamlValue op = root.required("operating_point");
  op.allow_only({"q", "q_deg", "bias_tension", "stiffness"});
  arm.operating_point.q = angles(op, "q", n);
  const Eigen::Index m = p.tendon_jacobian.rows();
  if (const auto bias = op.optional("bias_tension")) {
    arm.operating_point.bias_tension = bias->as_vector_or_scalar(m);
  }
  if (const auto stiffness = op.optional("stiffness")) {
    arm.operating_point.stiffness = stiffness->as_vector_or_scalar(m);
  }
  // The physical checks (sizes, rank, definiteness, monotone NST) live in the model, which names
  // the key; the file's name in front, without a line (the root's would point elsewhere).
  with_file(path, [&] { return ArmModel(p).joints(); });
  return arm;
}

}  // namespace sdre
