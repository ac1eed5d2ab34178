// Cost of one CSV number: write_shortest_double (analysis/shortest_double.hpp) against
// std::to_chars, which writes the same bytes, on the numbers of the paper's 1 s SDRE run on the
// bilinear plant (the 24 a sample of its trajectory.csv: times, states, inputs, elongations,
// tensions, V, solve times, residuals) and on random doubles of every exponent (about half of
// those are 2^53 or above, or subnormal, which write_shortest_double hands to std::to_chars). Run
// both in one process and compare their ratio: this machine's absolute times drift.
#include <benchmark/benchmark.h>

#include <charconv>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "analysis/shortest_double.hpp"
#include "experiments/experiment_runner.hpp"

namespace {

const std::vector<double>& paper_numbers() {
  static const std::vector<double> numbers = [] {
    sdre::ExperimentConfig config = sdre::load_experiment_file(
        std::string(SDRE_SOURCE_DIR) + "/experiments/nakayama2015/bilinear-plant.yaml");
    config.plant.exact_hold = true;
    const sdre::ExperimentSetup setup = sdre::make_experiment_setup(config);
    const sdre::ControllerRun run = sdre::run_controller(config, setup, config.controllers[0]);
    std::vector<double> all;
    for (const sdre::TrajectorySampleView& s : run.trajectory.samples) {
      all.push_back(s.t);
      for (const auto* v : {&s.x, &s.u, &s.elongation, &s.tension})
        all.insert(all.end(), v->data(), v->data() + v->size());
      all.insert(all.end(), {s.lyapunov, s.solve_us, s.residual});
    }
    return all;
  }();
  return numbers;
}

const std::vector<double>& random_numbers() {
  static const std::vector<double> numbers = [] {
    std::mt19937_64 random(2015);
    std::vector<double> all;
    while (all.size() < 1 << 16) {
      const std::uint64_t bits = random();
      double value = 0.0;
      std::memcpy(&value, &bits, sizeof(value));
      if (value == value) all.push_back(value);  // not NaN
    }
    return all;
  }();
  return numbers;
}

template <class Write>
void format_all(benchmark::State& state, const std::vector<double>& numbers, Write write) {
  char buffer[sdre::kShortestDoubleRoom];
  std::size_t k = 0;
  for (auto _ : state) {
    char* end = write(buffer, numbers[k]);
    benchmark::DoNotOptimize(end);
    benchmark::ClobberMemory();
    k = k + 1 == numbers.size() ? 0 : k + 1;
  }
}

char* with_to_chars(char* out, double value) {
  return std::to_chars(out, out + sdre::kShortestDoubleRoom, value).ptr;
}

void BM_PaperNumbers_WriteShortestDouble(benchmark::State& state) {
  format_all(state, paper_numbers(), sdre::write_shortest_double);
}
void BM_PaperNumbers_ToChars(benchmark::State& state) {
  format_all(state, paper_numbers(), with_to_chars);
}
void BM_RandomNumbers_WriteShortestDouble(benchmark::State& state) {
  format_all(state, random_numbers(), sdre::write_shortest_double);
}
void BM_RandomNumbers_ToChars(benchmark::State& state) {
  format_all(state, random_numbers(), with_to_chars);
}

}  // namespace

BENCHMARK(BM_PaperNumbers_WriteShortestDouble);
BENCHMARK(BM_PaperNumbers_ToChars);
BENCHMARK(BM_RandomNumbers_WriteShortestDouble);
BENCHMARK(BM_RandomNumbers_ToChars);
BENCHMARK_MAIN();
