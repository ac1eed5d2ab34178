// The sampled-data loop of `sdre run`: the paper's 1 s SDRE run (1,001 samples) on each plant,
// with the per-sample cost split into the Riccati solve, the CVODE integration and recording.
#include <benchmark/benchmark.h>

#include <string>

#include "experiments/experiment_runner.hpp"

namespace {

sdre::ExperimentConfig paper_config(const std::string& plant, const std::string& backend) {
  sdre::ExperimentConfig config = sdre::load_experiment_file(std::string(SDRE_SOURCE_DIR) +
                                                             "/experiments/nakayama2015/" + plant);
  for (auto& c : config.controllers) c.backend = backend;
  return config;
}

void run_loop(benchmark::State& state, const std::string& plant, const std::string& backend) {
  const sdre::ExperimentConfig config = paper_config(plant, backend);
  const sdre::ExperimentSetup setup = sdre::make_experiment_setup(config);
  sdre::LoopTiming total;
  double samples = 0;
  for (auto _ : state) {
    const sdre::ControllerRun run = sdre::run_controller(config, setup, config.controllers[0]);
    if (run.status != sdre::RunStatus::kComplete) state.SkipWithError(run.reason.c_str());
    total.solve_s += run.timing.solve_s;
    total.integrate_s += run.timing.integrate_s;
    total.record_s += run.timing.record_s;
    samples += static_cast<double>(run.trajectory.samples.size());
  }
  state.counters["solve_us_per_sample"] = 1e6 * total.solve_s / samples;
  state.counters["integrate_us_per_sample"] = 1e6 * total.integrate_s / samples;
  state.counters["record_us_per_sample"] = 1e6 * total.record_s / samples;
}

}  // namespace

BENCHMARK_CAPTURE(run_loop, bilinear_newton_kleinman, "bilinear-plant.yaml", "newton-kleinman")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_loop, bilinear_schur, "bilinear-plant.yaml", "schur")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_loop, nonlinear_newton_kleinman, "paper.yaml", "newton-kleinman")
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
