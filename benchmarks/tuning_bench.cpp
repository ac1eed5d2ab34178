// Parallel efficiency of the tuning study (experiments/nakayama2015/tune.yaml).
//
// BM_EvaluateBatch/W: a fixed batch of 16 points of the study's decision space (a deterministic
//   grid between the bounds) evaluated by W threads, each point on one thread with all its
//   initial states in sequence — the form of a stage's parallel starts. Parallel efficiency
//   E(W) = t(1) / (W · t(W)) from the real times of /1 and /W.
// BM_EvaluateStates/W: one point with three initial states (the study's and two more) run on W
//   threads — the form of a single NLopt run's evaluations.
// BM_Study/W: the whole study of tune.yaml on W threads (one iteration; evaluations as counter).
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <thread>
#include <vector>

#include "experiments/tuning_study.hpp"

namespace {

const sdre::TuningStudyConfig& study() {
  static const sdre::TuningStudyConfig s =
      sdre::load_tuning_study(std::string(SDRE_SOURCE_DIR) + "/experiments/nakayama2015/tune.yaml");
  return s;
}

// The study with two more initial states (joint 2 from 60° and joint 1 from 30° off), for the
// state-parallel evaluation.
const sdre::TuningStudyConfig& study_with_states() {
  static const sdre::TuningStudyConfig s = [] {
    sdre::TuningStudyConfig c = study();
    const double deg = 3.14159265358979323846 / 180.0;
    const Eigen::VectorXd target = c.experiment.scenario.q_target;
    c.initial_states.push_back(
        {target + Eigen::Vector2d(0.0, -60.0 * deg), c.initial_states[0].qdot});
    c.initial_states.push_back(
        {target + Eigen::Vector2d(30.0 * deg, 0.0), c.initial_states[0].qdot});
    return c;
  }();
  return s;
}

// CPU seconds of the whole process (every thread): with the wall time it separates the cost of
// the parallel code (CPU per evaluation should not grow with W) from how many cores the machine
// actually gave (wall speed-up).
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::vector<Eigen::VectorXd> batch() {
  const Eigen::VectorXd lo = sdre::decision_lower(study()), hi = sdre::decision_upper(study());
  std::vector<Eigen::VectorXd> points;
  for (int i = 0; i < 16; ++i) {
    Eigen::VectorXd x(lo.size());
    for (Eigen::Index d = 0; d < x.size(); ++d) {
      // A scrambled grid in the lower-gain half, where the runs complete (no early divergence).
      const double f = 0.25 + 0.5 * std::fmod(0.618034 * (i + 1) * (d + 1), 1.0) * 0.6;
      x[d] = lo[d] + f * (hi[d] - lo[d]);
    }
    points.push_back(x);
  }
  return points;
}

void BM_EvaluateBatch(benchmark::State& state) {
  const int workers = static_cast<int>(state.range(0));
  const sdre::TuningEvaluator evaluator(study());
  const auto points = batch();
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    std::vector<double> objective(points.size());
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(workers));
    for (int w = 0; w < workers; ++w) {
      pool.emplace_back([&, w] {
        for (auto i = static_cast<std::size_t>(w); i < points.size();
             i += static_cast<std::size_t>(workers)) {
          objective[i] = evaluator.evaluate(points[i], 1).objective;
        }
      });
    }
    for (auto& t : pool) t.join();
    benchmark::DoNotOptimize(objective.data());
  }
  const auto evaluations = static_cast<double>(points.size() * state.iterations());
  state.counters["evaluations_per_s"] =
      benchmark::Counter(evaluations, benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_evaluation"] = 1e3 * (process_cpu_seconds() - cpu0) / evaluations;
}
BENCHMARK(BM_EvaluateBatch)->Arg(1)->Arg(2)->Arg(4)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_EvaluateStates(benchmark::State& state) {
  const int workers = static_cast<int>(state.range(0));
  const sdre::TuningEvaluator evaluator(study_with_states());
  const Eigen::VectorXd x = batch()[3];
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.evaluate(x, workers).objective);
  state.counters["states"] = static_cast<double>(study_with_states().initial_states.size());
}
BENCHMARK(BM_EvaluateStates)->Arg(1)->Arg(2)->Arg(3)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_Study(benchmark::State& state) {
  sdre::TuningOptions options;
  options.threads = static_cast<int>(state.range(0));
  std::size_t evaluations = 0;
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) evaluations = sdre::run_tuning_study(study(), options).history.size();
  state.counters["evaluations"] = static_cast<double>(evaluations);
  state.counters["cpu_s"] = process_cpu_seconds() - cpu0;
}
BENCHMARK(BM_Study)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
