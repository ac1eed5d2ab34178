// The ipopt-lmi Riccati backend (the slow independent route) against the Schur backend on the
// paper's SDRE (data/benchmarks/nakayama2015-printed-sdre.json), one solve per iteration, cycling
// over 20 samples of the 2000-sample dq2 sweep: either the first 20 consecutive samples (-90 deg
// and the next 19 steps of 0.068 deg, what the SDRE loop sees: "Consecutive") or 20 samples spread
// over the whole sweep -90..45 deg, ends included (steps of 7.1 deg: "Spread"). ipopt-lmi runs
// cold, and warm: every solve but the very first from the previous solve's X (so the wrap from
// the last sample back to the first is warm too). Counters: Ipopt iterations per solve, the worst
// relative difference to Schur, the worst normalised CARE residual, and the failures.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "solvers/riccati_solver.hpp"

namespace {

Eigen::MatrixXd matrix_from_json(const nlohmann::json& rows) {
  Eigen::MatrixXd m(rows.size(), rows.at(0).size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j) m(i, j) = rows[i][j].get<double>();
  return m;
}

struct Paper {
  Eigen::MatrixXd A, Q, R;
  std::vector<Eigen::MatrixXd> B;  // B(dq2) at the 20 samples
};

// Consecutive: samples 0..19; spread: round(1999 s / 19) for s = 0..19.
Paper load_paper(bool spread) {
  std::ifstream in(std::string(SDRE_SOURCE_DIR) +
                   "/data/benchmarks/nakayama2015-printed-sdre.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  Paper q{matrix_from_json(j["A"]), matrix_from_json(j["Q"]), matrix_from_json(j["R"]), {}};
  const Eigen::MatrixXd E = matrix_from_json(j["E"]), F2 = matrix_from_json(j["F2"]);
  for (int s = 0; s < 20; ++s) {
    const long k = spread ? std::lround(1999.0 * s / 19.0) : s;
    q.B.emplace_back(E + F2 * ((-90.0 + 135.0 * static_cast<double>(k) / 1999.0) * M_PI / 180.0));
  }
  return q;
}

const Paper& paper(bool spread) {
  static const Paper consecutive = load_paper(false), whole = load_paper(true);
  return spread ? whole : consecutive;
}

void run(benchmark::State& state, const char* backend, bool warm, bool spread) {
  const Paper& p = paper(spread);
  auto solver = sdre::make_riccati_solver(backend);
  auto schur = sdre::make_riccati_solver("schur");
  std::vector<Eigen::MatrixXd> reference;
  for (const Eigen::MatrixXd& B : p.B) reference.push_back(schur->solve({p.A, B, p.Q, p.R}).X);
  sdre::RiccatiResult r;
  Eigen::MatrixXd previous;
  std::size_t k = 0;
  double iterations = 0, worst = 0, worst_residual = 0, failures = 0, solves = 0;
  for (auto _ : state) {
    const bool use_warm = warm && solves > 0;
    solver->solve({p.A, p.B[k], p.Q, p.R}, use_warm ? &previous : nullptr, r);
    state.PauseTiming();
    if (r.ok()) {
      worst = std::max(worst, (r.X - reference[k]).norm() / reference[k].norm());
      worst_residual = std::max(worst_residual, r.residual);
      previous = r.X;
    } else {
      ++failures;
      previous = reference[k];
    }
    iterations += r.iterations;
    ++solves;
    k = (k + 1) % p.B.size();
    state.ResumeTiming();
  }
  state.counters["iterations"] = iterations / solves;
  state.counters["rel_diff_to_schur"] = worst;
  state.counters["residual"] = worst_residual;
  state.counters["failures"] = failures;
}

void BM_Schur(benchmark::State& s) { run(s, "schur", false, false); }
void BM_IpoptLmiColdConsecutive(benchmark::State& s) { run(s, "ipopt-lmi", false, false); }
void BM_IpoptLmiWarmConsecutive(benchmark::State& s) { run(s, "ipopt-lmi", true, false); }
void BM_IpoptLmiColdSpread(benchmark::State& s) { run(s, "ipopt-lmi", false, true); }
void BM_IpoptLmiWarmSpread(benchmark::State& s) { run(s, "ipopt-lmi", true, true); }

}  // namespace

BENCHMARK(BM_Schur)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IpoptLmiColdConsecutive)->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK(BM_IpoptLmiWarmConsecutive)->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK(BM_IpoptLmiColdSpread)->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK(BM_IpoptLmiWarmSpread)->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK_MAIN();
