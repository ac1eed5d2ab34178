// The ipopt-lmi Riccati backend (the slow independent route) against the Schur backend on the
// paper's SDRE (data/benchmarks/nakayama2015-printed-sdre.json), one solve per iteration over
// a 20-sample stretch of the dq2 sweep. ipopt-lmi runs cold and warm (from the previous
// sample's X). Counters: Ipopt iterations per solve, the worst relative difference to Schur,
// the worst normalised CARE residual, and the failures.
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
  std::vector<Eigen::MatrixXd> B;  // B(dq2) along the sweep
};

const Paper& paper() {
  static const Paper p = [] {
    std::ifstream in(std::string(SDRE_SOURCE_DIR) +
                     "/data/benchmarks/nakayama2015-printed-sdre.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    Paper q{matrix_from_json(j["A"]), matrix_from_json(j["Q"]), matrix_from_json(j["R"]), {}};
    const Eigen::MatrixXd E = matrix_from_json(j["E"]), F2 = matrix_from_json(j["F2"]);
    for (int k = 0; k < 20; ++k)
      q.B.push_back(E + F2 * ((-90.0 + 135.0 * k / 1999.0) * M_PI / 180.0));
    return q;
  }();
  return p;
}

void run(benchmark::State& state, const char* backend, bool warm) {
  const Paper& p = paper();
  auto solver = sdre::make_riccati_solver(backend);
  auto schur = sdre::make_riccati_solver("schur");
  std::vector<Eigen::MatrixXd> reference;
  for (const Eigen::MatrixXd& B : p.B) reference.push_back(schur->solve({p.A, B, p.Q, p.R}).X);
  sdre::RiccatiResult r;
  Eigen::MatrixXd previous;
  std::size_t k = 0;
  double iterations = 0, worst = 0, worst_residual = 0, failures = 0, solves = 0;
  for (auto _ : state) {
    const bool use_warm = warm && k > 0;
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

void BM_Schur(benchmark::State& s) { run(s, "schur", false); }
void BM_IpoptLmiCold(benchmark::State& s) { run(s, "ipopt-lmi", false); }
void BM_IpoptLmiWarm(benchmark::State& s) { run(s, "ipopt-lmi", true); }

}  // namespace

BENCHMARK(BM_Schur)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IpoptLmiCold)->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK(BM_IpoptLmiWarm)->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK_MAIN();
