// The SDRE hot path: one CARE per sample on the paper's sweep (data/benchmarks/
// nakayama2015-printed-sdre.json, B = E + F2 dq2 at 2000 values of dq2 from -90 to +45 deg,
// visited in order, n = 4, m = 6), for every backend cold and warm (warm: the previous sample's X
// as the start, as the SDRE controller does) and for SLICOT SB02MD in the same process. One
// benchmark iteration is one solve; the sweep is cycled. Counters: Newton steps per solve.
// Compare ratios within one run (the machine is shared): `build/bin/riccati_bench
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true` gives medians.
// Also the pieces of a cold Schur solve (8x8 Hamiltonian Schur form and reordering, a 4x4
// Kronecker Lyapunov solve) for profiling.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/controller.hpp"
#include "solvers/detail/slicot_sb02md.hpp"
#include "solvers/lyapunov.hpp"
#include "solvers/real_schur.hpp"
#include "solvers/riccati_solver.hpp"

namespace {

struct Sweep {
  Eigen::MatrixXd A, Q, R;
  std::vector<Eigen::MatrixXd> B;
};

Eigen::MatrixXd read_matrix(const nlohmann::json& j, const std::string& key) {
  const nlohmann::json& rows = j.at(key);
  Eigen::MatrixXd m(rows.size(), rows.at(0).size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t k = 0; k < rows[i].size(); ++k) m(i, k) = rows[i][k].get<double>();
  return m;
}

const Sweep& paper_sweep() {
  static const Sweep sweep = [] {
    const std::string file =
        std::string(SDRE_SOURCE_DIR) + "/data/benchmarks/nakayama2015-printed-sdre.json";
    std::ifstream in(file);
    if (!in) throw std::runtime_error(file + ": cannot open the benchmark problem");
    const nlohmann::json j = nlohmann::json::parse(in);
    Sweep s;
    s.A = read_matrix(j, "A");
    s.Q = read_matrix(j, "Q");
    s.R = read_matrix(j, "R");
    const Eigen::MatrixXd E = read_matrix(j, "E"), F = read_matrix(j, "F2");
    const int samples = 2000;
    for (int k = 0; k < samples; ++k) {
      const double dq2 = (-90.0 + 135.0 * k / (samples - 1)) * M_PI / 180.0;
      s.B.emplace_back(E + F * dq2);
    }
    return s;
  }();
  return sweep;
}

void BM_Sb02md(benchmark::State& state) {
  const Sweep& s = paper_sweep();
  sdre::detail::Sb02md slicot(4);
  std::size_t k = 0;
  for (auto _ : state) {
    const int info = slicot.solve(s.A, s.B[k], s.Q, s.R);
    if (info != 0) state.SkipWithError("SB02MD failed");
    benchmark::DoNotOptimize(slicot.x().data());
    k = (k + 1) % s.B.size();
  }
}
BENCHMARK(BM_Sb02md);

// loop: the settings of the SDRE controller (sdre_loop_riccati_settings: no closed-loop
// eigenvalues, no rcond estimate); otherwise RiccatiSettings defaults.
void BM_Backend(benchmark::State& state, const char* name, bool warm, bool loop = false) {
  const Sweep& s = paper_sweep();
  auto solver = sdre::make_riccati_solver(
      name, loop ? sdre::sdre_loop_riccati_settings() : sdre::RiccatiSettings{});
  sdre::RiccatiResult result;
  Eigen::MatrixXd previous;
  std::size_t k = 0;
  double steps = 0;
  for (auto _ : state) {
    const sdre::RiccatiProblem problem{s.A, s.B[k], s.Q, s.R};
    solver->solve(problem, (warm && k != 0) ? &previous : nullptr, result);
    if (!result.ok()) state.SkipWithError(result.detail.c_str());
    if (warm) previous = result.X;
    steps += result.iterations;
    k = (k + 1) % s.B.size();
  }
  state.counters["steps"] = benchmark::Counter(steps, benchmark::Counter::kAvgIterations);
}
BENCHMARK_CAPTURE(BM_Backend, schur_cold, "schur", false);
BENCHMARK_CAPTURE(BM_Backend, schur_warm, "schur", true);
BENCHMARK_CAPTURE(BM_Backend, newton_kleinman_cold, "newton-kleinman", false);
BENCHMARK_CAPTURE(BM_Backend, newton_kleinman_warm, "newton-kleinman", true);
BENCHMARK_CAPTURE(BM_Backend, schur_cold_loop, "schur", false, true);
BENCHMARK_CAPTURE(BM_Backend, newton_kleinman_warm_loop, "newton-kleinman", true, true);

// The scaled Hamiltonian of the middle of the sweep: its Schur form with U, then the reordering.
void BM_HamiltonianSchur(benchmark::State& state) {
  const Sweep& s = paper_sweep();
  const Eigen::MatrixXd G = s.B[1000] * s.R.llt().solve(s.B[1000].transpose());
  Eigen::MatrixXd H(8, 8);
  H << s.A, -G, -s.Q, -s.A.transpose();
  sdre::RealSchur schur(8);
  double sweeps = 0;
  for (auto _ : state) {
    if (!schur.compute(H, true)) state.SkipWithError("QR failed");
    if (state.range(0) != 0) benchmark::DoNotOptimize(schur.reorder_stable_first());
    sweeps += schur.sweeps();
  }
  state.counters["sweeps"] = benchmark::Counter(sweeps, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_HamiltonianSchur)->Arg(0)->Arg(1);

void BM_KroneckerLyapunov(benchmark::State& state) {
  const Sweep& s = paper_sweep();
  const Eigen::MatrixXd G = s.B[1000] * s.R.llt().solve(s.B[1000].transpose());
  const sdre::RiccatiResult r =
      sdre::make_riccati_solver("schur")->solve({s.A, s.B[1000], s.Q, s.R});
  const Eigen::MatrixXd ac = s.A - G * r.X;
  sdre::LyapunovSettings settings;
  settings.method = state.range(0) != 0 ? sdre::LyapunovMethod::kKronecker
                                        : sdre::LyapunovMethod::kBartelsStewart;
  sdre::LyapunovSolver lyapunov(settings);
  Eigen::MatrixXd y(4, 4);
  for (auto _ : state) {
    benchmark::DoNotOptimize(lyapunov.solve(ac, s.Q, y));
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK(BM_KroneckerLyapunov)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
