#pragma once
// The sampled-data loop behind `sdre run`: for every controller of an experiment, from the
// initial state, at each sample t_k = k T the controller computes u from the measured state and
// the plant is integrated by CVODE to t_{k+1} with u held (zero-order hold).
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "analysis/run_metrics.hpp"
#include "analysis/trajectory.hpp"
#include "core/bilinear_model.hpp"
#include "core/plant.hpp"
#include "experiments/experiment_file.hpp"
#include "solvers/ode_integrator.hpp"

namespace sdre {

// Everything a run needs that does not change between controllers.
struct ExperimentSetup {
  ArmModel arm;
  OperatingPoint op;
  BilinearModel model;           // what every controller uses (eq. 37)
  std::unique_ptr<Plant> plant;  // what the controllers act on
};

// Throws std::invalid_argument when the operating point cannot be formed.
ExperimentSetup make_experiment_setup(const ExperimentConfig& config);

enum class RunStatus { kComplete, kFailed, kInterrupted };
std::string to_string(RunStatus status);

struct LoopTiming {
  double solve_s = 0.0;      // inside the controller (Riccati solves and gain)
  double integrate_s = 0.0;  // inside CVODE
  double record_s = 0.0;     // tendon state and the trajectory row
  double total_s = 0.0;
  // The CPU the loop ended on (sched_getcpu; -1 if unknown). The CPUs of one machine need not be
  // equally fast: on the machines of issue 4 one ran the same loop 1.3x slower than the other.
  int cpu = -1;
};

struct ControllerRun {
  ControllerConfig config;
  RunStatus status = RunStatus::kComplete;
  std::string reason;  // why it failed or stopped; empty when complete
  Trajectory trajectory;
  RunMetrics metrics;
  SolverStatistics solver;
  OdeStatistics integrator;
  LoopTiming timing;
  std::string first_fallback;  // the words of the first failed solve, if any
  bool csv_written = false;    // RunOptions::csv_path holds the trajectory's CSV
};

struct RunOptions {
  bool progress = false;                    // a progress line on stderr
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT) to stop after this sample
  bool certificate = false;  // record V̇ (plant), xᵀΔXx (model) and λ_max(ΔX) at every sample
  // Called with each recorded sample; a non-empty answer ends the run there as failed with that
  // reason (a tuning study abandons a diverging run instead of integrating it to the end).
  std::function<std::string(const TrajectorySample&)> check;
  // If set, the trajectory's CSV is written there as the run goes (TrajectoryCsvStream), whatever
  // the run's end; its folder must exist. A CSV that cannot be written throws std::runtime_error.
  std::string csv_path;
};

ControllerRun run_controller(const ExperimentConfig& config, const ExperimentSetup& setup,
                             const ControllerConfig& controller, const RunOptions& options = {});

}  // namespace sdre
