#pragma once
// An experiment (experiments/*/*.yaml): which arm, which scenario, which plant, which controllers.
//
//   arm: ../../data/arms/nakayama2015-printed.yaml     # relative to the experiment file
//   scenario: {q_target_deg: [-45, 90], q_initial_deg: [-45, 0], duration: 1.0, sample_time: 0.001}
//   plant: {model: nonlinear, coriolis: true, rtol: 1e-8, atol: 1e-10}
//   controllers:
//     - {name: SDRE, kind: sdre, backend: newton-kleinman, Q: 0.001, R: 10}
//     - {name: LQR,  kind: lqr,  backend: schur,           Q: 0.001, R: 10}
//
// Every key is checked (an unknown key is an error with its line); see README.md for all keys.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiments/arm_file.hpp"
#include "solvers/ode_integrator.hpp"

namespace sdre {

enum class PlantModel { kNonlinear, kBilinear, kLinear };
std::string to_string(PlantModel model);

enum class ControllerKind { kSdre, kLqr };
std::string to_string(ControllerKind kind);

// What an SDRE controller does at a state where the Riccati solve fails.
enum class FailurePolicyName { kHoldLastGain, kLqrGain };
// Where an SDRE controller's solves start (core's WarmStart): `warm_start: extrapolated` (the
// default; also `true`), `previous` or `none` (also `false`).
enum class WarmStartName { kExtrapolated, kPrevious, kNone };
std::string to_string(WarmStartName warm_start);

struct ScenarioConfig {
  Eigen::VectorXd q_target;      // q_o [rad]; default the arm file's operating point
  Eigen::VectorXd q_initial;     // q(0) [rad]
  Eigen::VectorXd qdot_initial;  // q'(0) [rad/s]; default 0
  double duration = 1.0;         // [s]
  double sample_time = 1e-3;     // [s], the zero-order-hold period
  double settling_band = 0.02;   // fraction of the largest initial joint error
};

struct PlantConfig {
  PlantModel model = PlantModel::kNonlinear;
  bool coriolis = true;                // nonlinear plant: keep h(q, q') (the paper drops it)
  OdeIntegratorSettings integrator{};  // rtol, atol, method, max_steps
  bool switching = true;               // nonlinear plant: restart at tendon kinks (root finding)
  // false: CVODE; true ("integrator: exact"): the matrix-exponential step of a plant that is
  // affine in x under the held input (the bilinear and linear plants only).
  bool exact_hold = false;
};

struct ControllerConfig {
  std::string name;
  ControllerKind kind = ControllerKind::kSdre;
  std::string backend = "newton-kleinman";
  Eigen::MatrixXd Q;
  Eigen::MatrixXd R;
  FailurePolicyName on_failure = FailurePolicyName::kHoldLastGain;
  WarmStartName warm_start = WarmStartName::kExtrapolated;
  // `extrapolation_degree: 1 | 2 | 3` (SdreControllerSettings::extrapolation_degree): the
  // polynomial through the last samples' X that an extrapolated warm start evaluates; 1, the
  // line, is what `extrapolated` meant in earlier versions of sdre.
  int extrapolation_degree = 3;
};

// One axis of the certificate's box: a named state (dq_i, dqdot_i) in the unit its key names
// (dq_2_deg: degrees, dqdot_2_deg_s: degrees per second, dq_2: rad, dqdot_2: rad/s).
struct RegionAxis {
  std::string key;                  // as written, e.g. "dq_2_deg"
  std::string state;                // e.g. "dq_2"
  int index = 0;                    // in x = [Δq; Δq']
  double to_si = 1.0;               // multiply a value in the key's unit to get SI
  std::string label;                // e.g. "Δq_2 [deg]"
  double lower = 0.0, upper = 0.0;  // in the key's unit
};

// The `certificate:` section: a box over named states (the others held at zero), its grid and
// the multistart search of the worst point.
struct CertificateConfig {
  bool present = false;
  std::vector<RegionAxis> axes;
  std::vector<int> grid;   // points per axis; default 101 (1-2 axes) or 11 (more)
  int multistart = 8;      // Ipopt starts seeded from the grid's worst points
  std::string controller;  // the SDRE controller certified; default the first SDRE one
};

struct ExperimentConfig {
  std::string path;      // the experiment file
  std::string arm_path;  // resolved
  ArmFile arm;
  ScenarioConfig scenario;
  PlantConfig plant;
  std::vector<ControllerConfig> controllers;
  CertificateConfig certificate;
  nlohmann::json resolved;  // the configuration as run, for the results files
};

// Whether the duration is a whole number of sample times, to 1e-9 of a sample (0.05 s of 1 ms
// samples is, though 0.05 / 0.001 rounds to 50.000000000000007): the loop runs that many.
bool whole_number_of_samples(double duration, double sample_time);

ExperimentConfig load_experiment_file(const std::string& path);
// The same from the file's text; `path` names it in messages and the arm is read relative to its
// folder (load_experiment_file reads the file and calls this).
ExperimentConfig parse_experiment_file(const std::string& text, const std::string& path);

}  // namespace sdre
