// Cost of one exact hold step (HoldPropagator::advance, the `integrator: exact` plant step) on the
// hold matrices of the paper's 1 s SDRE run on the bilinear plant: the run's 1,000 held inputs are
// recorded once, then replayed in order (as in the run, each step's balancing starts from the one
// before). Also on random 4 x 4 systems at T = 10 and 100 ms (||G||_1 about 0.3 and 3).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "experiments/experiment_runner.hpp"
#include "solvers/hold_propagator.hpp"

namespace {

struct HoldStep {
  Eigen::MatrixXd m;
  Eigen::VectorXd c, x;
};

std::vector<HoldStep> paper_hold_steps() {
  sdre::ExperimentConfig config = sdre::load_experiment_file(
      std::string(SDRE_SOURCE_DIR) + "/experiments/nakayama2015/bilinear-plant.yaml");
  config.plant.exact_hold = true;
  const sdre::ExperimentSetup setup = sdre::make_experiment_setup(config);
  const sdre::ControllerRun run = sdre::run_controller(config, setup, config.controllers[0]);
  const int n = setup.plant->state_size();
  std::vector<HoldStep> steps;
  for (std::size_t k = 0; k + 1 < run.trajectory.samples.size(); ++k) {
    const sdre::TrajectorySampleView sample = run.trajectory.samples[k];
    HoldStep step{Eigen::MatrixXd(n, n), Eigen::VectorXd(n), sample.x};
    setup.plant->hold_dynamics(sample.u, step.m, step.c);
    steps.push_back(std::move(step));
  }
  return steps;
}

void replay(benchmark::State& state, const std::vector<HoldStep>& steps, double t) {
  sdre::HoldPropagator propagator(static_cast<int>(steps.front().x.size()));
  Eigen::VectorXd x(steps.front().x.size());
  std::size_t k = 0;
  for (auto _ : state) {
    const HoldStep& step = steps[k];
    x = step.x;
    propagator.advance(step.m, step.c, t, x);
    benchmark::DoNotOptimize(x.data());
    k = k + 1 == steps.size() ? 0 : k + 1;
  }
}

void BM_PaperHoldStep(benchmark::State& state) {
  static const std::vector<HoldStep> steps = paper_hold_steps();
  replay(state, steps, 1e-3);
}

void BM_RandomHoldStep(benchmark::State& state) {
  std::mt19937 rng(2015);
  std::normal_distribution<double> normal;
  std::vector<HoldStep> steps(
      64, HoldStep{Eigen::MatrixXd(4, 4), Eigen::VectorXd(4), Eigen::VectorXd(4)});
  for (HoldStep& s : steps) {
    for (Eigen::Index i = 0; i < s.m.size(); ++i) s.m.data()[i] = 10.0 * normal(rng);
    for (Eigen::Index i = 0; i < 4; ++i) s.c(i) = normal(rng), s.x(i) = normal(rng);
  }
  replay(state, steps, static_cast<double>(state.range(0)) * 1e-3);
}

}  // namespace

BENCHMARK(BM_PaperHoldStep);
// T = 10 ms and 100 ms: ||G||_1 about 0.3 and 3 (before balancing).
BENCHMARK(BM_RandomHoldStep)->Arg(10)->Arg(100);

BENCHMARK_MAIN();
