#include "experiments/experiment_file.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <set>
#include <stdexcept>

#include "experiments/json_io.hpp"
#include "experiments/yaml_reader.hpp"
#include "solvers/riccati_solver.hpp"

namespace sdre {

bool whole_number_of_samples(double duration, double sample_time) {
  const double samples = duration / sample_time;
  return std::abs(samples - std::round(samples)) <= 1e-9 * std::max(1.0, samples);
}

std::string to_string(PlantModel model) {
  switch (model) {
    case PlantModel::kNonlinear:
      return "nonlinear";
    case PlantModel::kBilinear:
      return "bilinear";
    case PlantModel::kLinear:
      return "linear";
  }
  return "unknown";
}

std::string to_string(ControllerKind kind) {
  return kind == ControllerKind::kSdre ? "sdre" : "lqr";
}

std::string to_string(WarmStartName warm_start) {
  return warm_start == WarmStartName::kExtrapolated ? "extrapolated"
         : warm_start == WarmStartName::kPrevious   ? "previous"
                                                    : "none";
}

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// An angle vector given in degrees as `<key>_deg` or in radians as `<key>`, at most one of them.
std::optional<Eigen::VectorXd> angles(const YamlValue& map, const std::string& key,
                                      Eigen::Index n) {
  const bool deg = map.has(key + "_deg");
  const bool rad = map.has(key);
  if (deg && rad) {
    throw std::invalid_argument(map.where() + ": give only one of '" + key + "' and '" + key +
                                "_deg'");
  }
  if (!deg && !rad) return std::nullopt;
  const YamlValue value = map.required(deg ? key + "_deg" : key);
  const std::vector<double> v = value.as_vector();
  if (static_cast<Eigen::Index>(v.size()) != n) {
    value.fail("a list of " + std::to_string(n) + " numbers (one per joint)");
  }
  Eigen::VectorXd out = Eigen::Map<const Eigen::VectorXd>(v.data(), n);
  if (deg) out *= kDeg;
  return out;
}

// A weight: a scalar s (s·I), a list (diagonal) or a full matrix; then checked symmetric and
// positive (semi)definite.
Eigen::MatrixXd weight(const YamlValue& value, Eigen::Index size, bool definite) {
  Eigen::MatrixXd w;
  if (value.is_scalar()) {
    w = value.as_double() * Eigen::MatrixXd::Identity(size, size);
  } else if (value.is_sequence() && value.size() > 0 && value[0].is_sequence()) {
    w = value.as_matrix();
    if (w.rows() != size || w.cols() != size) {
      value.fail("a " + std::to_string(size) + "×" + std::to_string(size) + " matrix");
    }
  } else {
    w = value.as_vector_or_scalar(size).asDiagonal();
  }
  if ((w - w.transpose()).cwiseAbs().maxCoeff() > 1e-12 * w.cwiseAbs().maxCoeff()) {
    value.fail("a symmetric matrix");
  }
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(w).eigenvalues();
  if (definite ? !(eig.minCoeff() > 0.0) : eig.minCoeff() < -1e-12 * eig.cwiseAbs().maxCoeff()) {
    value.fail(definite ? "a symmetric positive definite weight (R > 0)"
                        : "a symmetric positive semidefinite weight (Q ≥ 0)");
  }
  return w;
}

template <class Enum>
Enum choice(const YamlValue& value, std::initializer_list<std::pair<const char*, Enum>> options) {
  const std::string name = value.as_string();
  std::string list;
  for (const auto& [spelling, e] : options) {
    if (name == spelling) return e;
    list += (list.empty() ? "'" : ", '") + std::string(spelling) + "'";
  }
  value.fail("one of " + list);
}

nlohmann::json weight_json(const Eigen::MatrixXd& w) {
  if (w.isDiagonal(0.0)) return vector_to_json(w.diagonal());
  return matrix_to_json(w);
}

RegionAxis region_axis(const YamlValue& bounds_value, const std::string& key, Eigen::Index joints) {
  RegionAxis axis;
  axis.key = key;
  // <dq|dqdot>_<joint>[_deg | _deg_s]
  std::string rest = key;
  std::string unit;
  for (const char* suffix : {"_deg_s", "_deg"}) {
    const std::string sfx(suffix);
    if (rest.size() > sfx.size() && rest.compare(rest.size() - sfx.size(), sfx.size(), sfx) == 0) {
      unit = sfx;
      rest.resize(rest.size() - sfx.size());
      break;
    }
  }
  const bool rate = rest.rfind("dqdot_", 0) == 0;
  const bool angle = !rate && rest.rfind("dq_", 0) == 0;
  // (A key shorter than "dq_" is neither; substr past its end would throw std::out_of_range.)
  const std::string number = rate || angle ? rest.substr(rate ? 6 : 3) : std::string();
  int joint = 0;
  try {
    std::size_t used = 0;
    joint = std::stoi(number, &used);
    if (used != number.size()) joint = 0;
  } catch (const std::exception&) {
    joint = 0;
  }
  const bool unit_ok = unit.empty() || (angle && unit == "_deg") || (rate && unit == "_deg_s");
  if ((!rate && !angle) || joint < 1 || joint > joints || !unit_ok) {
    throw std::invalid_argument(bounds_value.where() + ": unknown state '" + key +
                                "': expected dq_<j> [rad], dq_<j>_deg, dqdot_<j> [rad/s] or "
                                "dqdot_<j>_deg_s with j in 1.." +
                                std::to_string(joints));
  }
  axis.state = (rate ? "dqdot_" : "dq_") + std::to_string(joint);
  axis.index = (rate ? static_cast<int>(joints) : 0) + joint - 1;
  axis.to_si = unit.empty() ? 1.0 : kDeg;
  const std::string symbol = rate ? "Δq̇_" : "Δq_";
  axis.label = symbol + std::to_string(joint) + " [" +
               (unit.empty() ? (rate ? "rad/s" : "rad") : (rate ? "deg/s" : "deg")) + "]";
  const std::vector<double> b = bounds_value.as_vector();
  if (b.size() != 2 || !(b[0] < b[1]))
    bounds_value.fail("a non-empty interval [lower, upper] with lower < upper");
  axis.lower = b[0];
  axis.upper = b[1];
  return axis;
}

CertificateConfig load_certificate_section(const YamlValue& section, Eigen::Index joints,
                                           const std::vector<ControllerConfig>& controllers) {
  section.allow_only({"region", "grid", "multistart", "controller"});
  CertificateConfig c;
  c.present = true;
  const YamlValue region = section.required("region");
  if (!region.is_map() || region.size_of_map() == 0)
    region.fail("a mapping of state names to [lower, upper]");
  for (const std::string& key : region.keys()) {
    const RegionAxis axis = region_axis(region.required(key), key, joints);
    for (const RegionAxis& other : c.axes) {
      if (other.index == axis.index) region.required(key).fail("a state not already in the box");
    }
    c.axes.push_back(axis);
  }
  if (const auto grid = section.optional("grid")) {
    const std::vector<double> g = grid->as_vector();
    if (g.size() != c.axes.size())
      grid->fail("one point count per state of the region (" + std::to_string(c.axes.size()) + ")");
    for (double v : g) {
      if (v < 2 || v > 2001 || v != std::floor(v))
        grid->fail("whole numbers of points in [2, 2001]");
      c.grid.push_back(static_cast<int>(v));
    }
  } else {
    c.grid.assign(c.axes.size(), c.axes.size() <= 2 ? 101 : 11);
  }
  double points = 1;
  for (int g : c.grid) points *= g;
  if (points > 4e6) section.fail("a grid of at most 4 million points");
  if (const auto v = section.optional("multistart")) {
    const double starts = v->as_double();
    if (starts < 0 || starts > 1000 || starts != std::floor(starts))
      v->fail("a whole number of starts in [0, 1000]");
    c.multistart = static_cast<int>(starts);
  }
  if (const auto v = section.optional("controller")) {
    c.controller = v->as_string();
    bool found = false;
    for (const auto& cc : controllers)
      found = found || (cc.name == c.controller && cc.kind == ControllerKind::kSdre);
    if (!found) v->fail("the name of an SDRE controller of this experiment");
  } else {
    for (const auto& cc : controllers) {
      if (cc.kind == ControllerKind::kSdre) {
        c.controller = cc.name;
        break;
      }
    }
    if (c.controller.empty())
      section.fail("an experiment with at least one SDRE controller to certify");
  }
  return c;
}

}  // namespace

ExperimentConfig load_experiment_file(const std::string& path) {
  return parse_experiment_file(read_input_file(path), path);
}

ExperimentConfig parse_experiment_file(const std::string& text, const std::string& path) {
  const YamlValue root = parse_yaml_string(text, path);
  root.allow_only({"arm", "scenario", "plant", "controllers", "certificate"});
  ExperimentConfig config;
  config.path = path;

  const YamlValue arm_value = root.required("arm");
  const std::filesystem::path arm_path =
      std::filesystem::path(path).parent_path() / arm_value.as_string();
  config.arm_path = arm_path.lexically_normal().string();
  try {
    config.arm = load_arm_file(config.arm_path);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(arm_value.where() + ": in the arm file: " + e.what());
  }
  const auto n = static_cast<Eigen::Index>(config.arm.parameters.links.size());
  const Eigen::Index m = config.arm.parameters.tendon_jacobian.rows();

  ScenarioConfig& s = config.scenario;
  const YamlValue scenario = root.required("scenario");
  scenario.allow_only({"q_target", "q_target_deg", "q_initial", "q_initial_deg", "qdot_initial",
                       "qdot_initial_deg_s", "duration", "sample_time", "settling_band"});
  s.q_target = angles(scenario, "q_target", n).value_or(config.arm.operating_point.q);
  config.arm.operating_point.q = s.q_target;  // the model is built around the target
  const auto q_initial = angles(scenario, "q_initial", n);
  if (!q_initial) {
    throw std::invalid_argument(scenario.where() +
                                ": missing required key 'q_initial_deg' (or 'q_initial')");
  }
  s.q_initial = *q_initial;
  s.qdot_initial = Eigen::VectorXd::Zero(n);
  if (scenario.has("qdot_initial") && scenario.has("qdot_initial_deg_s")) {
    throw std::invalid_argument(scenario.where() +
                                ": give only one of 'qdot_initial' and 'qdot_initial_deg_s'");
  }
  if (const auto v = scenario.optional("qdot_initial")) s.qdot_initial = v->as_vector_or_scalar(n);
  if (const auto v = scenario.optional("qdot_initial_deg_s")) {
    s.qdot_initial = v->as_vector_or_scalar(n) * kDeg;
  }
  // At rest on the target nothing moves, and the settling band (2 % of no error) is empty: a run
  // within 4e-16 rad of the target reported that it never settles (review). With an initial
  // velocity the band is a fraction of the run's largest joint error (analysis/metrics.cpp).
  if ((s.q_initial - s.q_target).cwiseAbs().maxCoeff() == 0.0 &&
      s.qdot_initial.cwiseAbs().maxCoeff() == 0.0) {
    scenario.required(scenario.has("q_initial") ? "q_initial" : "q_initial_deg")
        .fail("an initial state off the target (q_target" +
              std::string(scenario.has("q_target") || scenario.has("q_target_deg")
                              ? ""
                              : ", the arm file's operating point") +
              ") or an initial velocity: at rest on the target the arm does not move, and the "
              "settling band, a fraction of the largest initial joint error, would be empty");
  }
  const YamlValue duration = scenario.required("duration");
  s.duration = duration.as_positive();
  const auto shortest = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return std::string(text);
  };
  const auto sample_time = scenario.optional("sample_time");
  if (sample_time) s.sample_time = sample_time->as_positive();
  if (s.sample_time > s.duration) {
    if (sample_time) sample_time->fail("a sample time no longer than the duration");
    duration.fail("a duration of at least one sample time (sample_time: " +
                  shortest(s.sample_time) + " s, the default)");
  }
  if (!whole_number_of_samples(s.duration, s.sample_time)) {
    duration.fail("a whole number of sample times (" + shortest(s.sample_time) +
                  " s): the run would end at another time");
  }
  if (s.duration / s.sample_time > 1e8) scenario.required("duration").fail("at most 1e8 samples");
  if (const auto v = scenario.optional("settling_band")) {
    s.settling_band = v->as_positive();
    if (s.settling_band >= 1.0) v->fail("a fraction in (0, 1), e.g. 0.02");
  }

  PlantConfig& p = config.plant;
  if (const auto plant = root.optional("plant")) {
    plant->allow_only({"model", "coriolis", "rtol", "atol", "method", "max_steps", "switching",
                       "initial_step", "integrator"});
    if (const auto v = plant->optional("model")) {
      p.model = choice<PlantModel>(*v, {{"nonlinear", PlantModel::kNonlinear},
                                        {"bilinear", PlantModel::kBilinear},
                                        {"linear", PlantModel::kLinear}});
    }
    if (const auto v = plant->optional("coriolis")) p.coriolis = v->as_bool();
    if (const auto v = plant->optional("switching")) p.switching = v->as_bool();
    if (const auto v = plant->optional("rtol")) {
      p.integrator.rtol = v->as_positive();
      if (p.integrator.rtol >= 1.0) v->fail("a relative tolerance in (0, 1)");
    }
    if (const auto v = plant->optional("atol")) p.integrator.atol = v->as_positive();
    if (const auto v = plant->optional("method")) {
      p.integrator.method =
          choice<OdeMethod>(*v, {{"bdf", OdeMethod::kBdf}, {"adams", OdeMethod::kAdams}});
    }
    if (const auto v = plant->optional("initial_step")) {
      p.integrator.initial_step = v->as_positive();
      if (p.integrator.initial_step > s.sample_time)
        v->fail("a first step no longer than the sample time");
    }
    if (const auto v = plant->optional("integrator")) {
      p.exact_hold = choice<bool>(*v, {{"cvode", false}, {"exact", true}});
      if (p.exact_hold && p.model == PlantModel::kNonlinear) {
        v->fail(
            "'cvode' for the nonlinear plant ('exact' steps only the bilinear and linear plants)");
      }
    }
    if (const auto v = plant->optional("max_steps")) {
      p.integrator.max_steps = v->as_whole_number(1, 1'000'000'000);
    }
  }

  const YamlValue controllers = root.required("controllers");
  if (controllers.size() == 0) controllers.fail("a non-empty list of controllers");
  std::set<std::string> names;
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    const YamlValue c = controllers[i];
    c.allow_only(
        {"name", "kind", "backend", "Q", "R", "on_failure", "warm_start", "extrapolation_degree"});
    ControllerConfig cc;
    const YamlValue name = c.required("name");
    cc.name = name.as_string();
    if (cc.name.empty() || cc.name.find_first_of("/\\ \t") != std::string::npos ||
        cc.name[0] == '.' || cc.name.size() > 128) {
      name.fail("a name usable as a directory (no spaces or slashes, at most 128 characters)");
    }
    // The files beside the controllers' folders in --out (run, report, certificate).
    for (const char* taken :
         {"summary.json", "report.html", "figures", "certificate.json", "certificate.html"}) {
      if (cc.name == taken || cc.name == std::string(taken) + ".tmp")
        name.fail(std::string("a name other than '") + taken + "', a file of the output folder");
    }
    if (!names.insert(cc.name).second) name.fail("a name not used by another controller");
    cc.kind = choice<ControllerKind>(
        c.required("kind"), {{"sdre", ControllerKind::kSdre}, {"lqr", ControllerKind::kLqr}});
    if (const auto v = c.optional("backend")) {
      cc.backend = v->as_string();
      const std::vector<std::string> known = riccati_solver_names();
      if (std::find(known.begin(), known.end(), cc.backend) == known.end()) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "'" : ", '") + k + "'";
        v->fail("one of " + list);
      }
    }
    cc.Q = weight(c.required("Q"), 2 * n, false);
    cc.R = weight(c.required("R"), m, true);
    if (const auto v = c.optional("on_failure")) {
      cc.on_failure =
          choice<FailurePolicyName>(*v, {{"hold-last-gain", FailurePolicyName::kHoldLastGain},
                                         {"lqr-gain", FailurePolicyName::kLqrGain}});
    }
    if (const auto v = c.optional("warm_start")) {
      // true and false as in files written before the choice had names.
      cc.warm_start = choice<WarmStartName>(*v, {{"extrapolated", WarmStartName::kExtrapolated},
                                                 {"previous", WarmStartName::kPrevious},
                                                 {"none", WarmStartName::kNone},
                                                 {"true", WarmStartName::kExtrapolated},
                                                 {"false", WarmStartName::kNone}});
    }
    if (const auto v = c.optional("extrapolation_degree")) {
      cc.extrapolation_degree = static_cast<int>(v->as_whole_number(1, 3));
    }
    config.controllers.push_back(std::move(cc));
  }

  if (const auto certificate = root.optional("certificate")) {
    config.certificate = load_certificate_section(*certificate, n, config.controllers);
  }

  // The configuration as it will run, every default filled in.
  nlohmann::json controllers_json = nlohmann::json::array();
  for (const auto& c : config.controllers) {
    controllers_json.push_back(
        {{"name", c.name},
         {"kind", to_string(c.kind)},
         {"backend", c.backend},
         {"Q", weight_json(c.Q)},
         {"R", weight_json(c.R)},
         {"on_failure",
          c.on_failure == FailurePolicyName::kHoldLastGain ? "hold-last-gain" : "lqr-gain"},
         {"warm_start", to_string(c.warm_start)},
         {"extrapolation_degree", c.extrapolation_degree}});
  }
  const auto& nst = config.arm.parameters.nst;
  config.resolved = {
      {"file", path},
      {"arm", config.arm_path},
      {"arm_name", config.arm.name},
      {"scenario",
       {{"q_target_deg", vector_to_json(s.q_target / kDeg)},
        {"q_initial_deg", vector_to_json(s.q_initial / kDeg)},
        {"qdot_initial_deg_s", vector_to_json(s.qdot_initial / kDeg)},
        {"duration", s.duration},
        {"sample_time", s.sample_time},
        {"settling_band", s.settling_band}}},
      {"plant",
       {{"model", to_string(p.model)},
        {"coriolis", p.coriolis},
        {"switching", p.switching},
        {"integrator", std::string(p.exact_hold ? "exact" : "cvode")},
        {"method", to_string(p.integrator.method)},
        {"rtol", p.integrator.rtol},
        {"atol", p.integrator.atol},
        {"initial_step", p.integrator.initial_step},
        {"max_steps", p.integrator.max_steps}}},
      {"nst",
       {{"fitted_range", {nst.fit_min, nst.fit_max}}, {"out_of_range", to_string(nst.policy)}}},
      {"controllers", controllers_json}};
  return config;
}

}  // namespace sdre
