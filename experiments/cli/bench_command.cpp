// `sdre bench riccati [--json]`: timings of every Riccati backend, cold and warm, on the paper's
// SDRE sweep (data/benchmarks/nakayama2015-printed-sdre.json: B = E + F2 dq2 at 2000 values of
// dq2 from -90 to +45 deg, visited in order), against SLICOT SB02MD measured in the same process,
// plus a scaling series on random stabilisable problems. Harness: one warm-up sweep, then
// `repetitions` sweeps; every solve is timed alone (steady_clock) and the median is reported.
// Every backend's ratio to SB02MD comes from passes of the two interleaved (time_backend).
#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "analysis/resources.hpp"
#include "core/controller.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/program.hpp"
#include "experiments/json_io.hpp"
#include "sdre/version.hpp"
#include "solvers/carex.hpp"
#include "solvers/detail/slicot_sb02md.hpp"
#include "solvers/riccati_solver.hpp"
#include "solvers/stabilisability.hpp"

namespace sdre::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct Problem {
  Eigen::MatrixXd A, B, Q, R;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The median of v[first..]: one pass's solves, in a vector that holds every pass.
double median_from(const std::vector<double>& v, std::size_t first) {
  return median(std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(first), v.end()));
}

Eigen::MatrixXd read_matrix(const nlohmann::json& j, const std::string& key) {
  if (!j.contains(key)) throw std::invalid_argument("benchmark problem: missing key '" + key + "'");
  return matrix_from_json(j.at(key), "benchmark problem, key '" + key + "'");
}

struct Series {
  std::vector<Problem> problems;
};

// One pass of SB02MD over the problems: the median time per solve [us]; failures counted.
double sb02md_pass(detail::Sb02md& slicot, const Series& s, std::vector<double>& times,
                   int& failures) {
  const std::size_t first = times.size();
  for (const Problem& p : s.problems) {
    const auto t0 = Clock::now();
    const int info = slicot.solve(p.A, p.B, p.Q, p.R);
    const auto t1 = Clock::now();
    if (info != 0) ++failures;
    times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  return median_from(times, first);
}

// Times `sweeps` passes over the problems (after one warm-up pass). Returns per-solve medians.
// loop: the SDRE controller's settings (sdre_loop_riccati_settings), else RiccatiSettings{}.
// Each timed pass is followed by a pass of SB02MD over the same problems, and the ratio to SB02MD
// is the median of the per-pass ratios: on a shared machine the two sides of a ratio must see
// the same load and clock, which move within seconds (SB02MD's time more than ours).
nlohmann::json time_backend(const std::string& name, const Series& s, bool warm, int sweeps,
                            bool loop = false) {
  auto solver = make_riccati_solver(name, loop ? sdre_loop_riccati_settings() : RiccatiSettings{});
  detail::Sb02md slicot(static_cast<int>(s.problems.front().A.rows()));
  RiccatiResult result;
  Eigen::MatrixXd previous;
  std::vector<double> times, slicot_times, ratios;
  std::vector<double> iterations;
  int failures = 0, slicot_failures = 0;
  for (int pass = 0; pass <= sweeps; ++pass) {
    bool first = true;
    const std::size_t pass_begin = times.size();
    for (const Problem& p : s.problems) {
      const RiccatiProblem problem{p.A, p.B, p.Q, p.R};
      const Eigen::MatrixXd* start = (warm && !first) ? &previous : nullptr;
      const auto t0 = Clock::now();
      solver->solve(problem, start, result);
      const auto t1 = Clock::now();
      if (!result.ok()) ++failures;
      if (warm) previous = result.X;
      first = false;
      if (pass == 0) continue;
      times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      iterations.push_back(result.iterations);
    }
    if (pass == 0) continue;
    const double pass_us = median_from(times, pass_begin);
    ratios.push_back(pass_us / sb02md_pass(slicot, s, slicot_times, slicot_failures));
  }
  return {{"backend", name},
          {"mode", warm ? "warm" : "cold"},
          {"settings", loop ? "loop" : "defaults"},
          {"median_us", median(times)},
          {"iterations_median", median(iterations)},
          {"solves", times.size()},
          {"failures", failures},
          {"ratio_to_sb02md", median(ratios)},
          {"ratio_to_sb02md_range",
           {*std::min_element(ratios.begin(), ratios.end()),
            *std::max_element(ratios.begin(), ratios.end())}},
          {"sb02md_interleaved_median_us", median(slicot_times)},
          {"sb02md_interleaved_failures", slicot_failures}};
}

nlohmann::json time_sb02md(const Series& s, int sweeps) {
  detail::Sb02md slicot(static_cast<int>(s.problems.front().A.rows()));
  std::vector<double> times;
  int failures = 0;
  for (int pass = 0; pass <= sweeps; ++pass) {
    sb02md_pass(slicot, s, times, failures);
    if (pass == 0) times.clear();  // the warm-up pass
  }
  return {{"backend", "slicot-sb02md"}, {"mode", "cold"},         {"median_us", median(times)},
          {"iterations_median", 0},     {"solves", times.size()}, {"failures", failures}};
}

Series paper_sweep(const std::string& file, int samples) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file + ": cannot open the benchmark problem");
  const nlohmann::json j = nlohmann::json::parse(in);
  const Eigen::MatrixXd A = read_matrix(j, "A"), E = read_matrix(j, "E"), F = read_matrix(j, "F2"),
                        Q = read_matrix(j, "Q"), R = read_matrix(j, "R");
  Series s;
  for (int k = 0; k < samples; ++k) {
    const double dq2 = (-90.0 + 135.0 * k / (samples - 1)) * M_PI / 180.0;
    s.problems.push_back({A, E + F * dq2, Q, R});
  }
  return s;
}

// A random stabilisable problem of size n (m = max(1, n / 2) inputs), then a drift of 1e-3 per
// step in A along a fixed direction: what a warm start sees in a loop.
Series random_series(int n, int steps, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  const int m = std::max(1, n / 2);
  auto random = [&](int r, int c) {
    Eigen::MatrixXd x(r, c);
    for (int i = 0; i < r; ++i)
      for (int k = 0; k < c; ++k) x(i, k) = normal(rng);
    return x;
  };
  Eigen::MatrixXd A, B;
  do {
    A = random(n, n) / std::sqrt(double(n));
    B = random(n, m);
  } while (!is_stabilisable(A, B));
  const Eigen::MatrixXd D = random(n, n) / std::sqrt(double(n));
  Series s;
  for (int k = 0; k < steps; ++k) {
    s.problems.push_back(
        {A + 1e-3 * k * D, B, Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Identity(m, m)});
  }
  return s;
}

struct BenchOptions {
  std::string what;
  bool json = false;
  int repetitions = 5;
  int samples = 2000;
  std::string data;  // --problem; empty: the shipped problem (analysis/resources.hpp)
};

// The shipped sweep, looked up only when a benchmark runs: every `sdre` command builds this
// command line, and the lookup's file-system probes would be paid by all of them.
constexpr const char* kShippedProblem = "data/benchmarks/nakayama2015-printed-sdre.json";

// Forward errors ||X - X_exact||_F / ||X_exact||_F on the CAREX closed-form cases, with the
// matrices (solvers/carex_table.py adds SciPy and prints the table).
// ipopt-lmi takes about a second per solve on the paper's problem: it is timed on a thinned
// sweep (every 100th point, one pass), only at n <= 8 in the scaling series and the CAREX table,
// and says so.
bool slow_backend(const std::string& name) { return name == "ipopt-lmi"; }

void run_carex(bool json) {
  nlohmann::json cases = nlohmann::json::array();
  for (const CarexCase& c : carex_closed_form_cases()) {
    const int n = static_cast<int>(c.A.rows());
    const Eigen::MatrixXd G = c.B * c.R.llt().solve(c.B.transpose());
    nlohmann::json row;
    row["case"] = c.name;
    row["n"] = n;
    row["kappa"] = n <= 8 ? care_condition_number(c.A, G, c.Q, c.X) : -1.0;
    detail::Sb02md slicot(n);
    const int info = slicot.solve(c.A, c.B, c.Q, c.R);
    row["errors"]["slicot-sb02md"] = info == 0 ? (slicot.x() - c.X).norm() / c.X.norm() : -1.0;
    for (const std::string& name : riccati_solver_names()) {
      if (slow_backend(name) && n > 8) continue;  // minutes per solve at n = 64
      RiccatiSettings settings;  // as tests/solvers/carex_test.cpp: case 2.4 is near the axis
      settings.imaginary_axis_tolerance = 1e-9;
      const RiccatiResult r = make_riccati_solver(name, settings)->solve({c.A, c.B, c.Q, c.R});
      row["errors"][name] = r.ok() ? (r.X - c.X).norm() / c.X.norm() : -1.0;
    }
    if (json) {
      row["A"] = matrix_to_json(c.A);
      row["B"] = matrix_to_json(c.B);
      row["Q"] = matrix_to_json(c.Q);
      row["R"] = matrix_to_json(c.R);
      row["X"] = matrix_to_json(c.X);
    }
    cases.push_back(row);
  }
  if (json) {
    std::cout
        << nlohmann::json{{"benchmark", "carex"}, {"git", kGitRevision}, {"cases", cases}}.dump()
        << "\n";
    return;
  }
  for (const nlohmann::json& c : cases) std::cout << c.dump() << "\n";
}

Series thinned(const Series& s, std::size_t stride) {
  Series out;
  for (std::size_t k = 0; k < s.problems.size(); k += stride) out.problems.push_back(s.problems[k]);
  return out;
}

void run_bench(const BenchOptions& o) {
  need_plugins("the ipopt-lmi backend");  // both benchmarks time every backend
  if (o.what == "carex") {
    run_carex(o.json);
    return;
  }
  if (o.what != "riccati") {
    throw std::invalid_argument("sdre bench: unknown benchmark '" + o.what +
                                "': known benchmarks are 'riccati', 'carex'");
  }
  if (o.repetitions < 1) throw std::invalid_argument("--repetitions must be >= 1");
  if (o.samples < 2) throw std::invalid_argument("--samples must be >= 2");
  std::string data = o.data;
  if (data.empty()) {
    const ResourceLookup problem = locate_resource(kShippedProblem);
    if (!problem) throw std::invalid_argument(problem.error + " (or pass --problem FILE)");
    data = problem.path;
  }
  const Series sweep = paper_sweep(data, o.samples);
  nlohmann::json cases = nlohmann::json::array();
  cases.push_back(time_sb02md(sweep, o.repetitions));
  for (const std::string& name : riccati_solver_names()) {
    const bool slow = slow_backend(name);
    const Series series = slow ? thinned(sweep, 100) : sweep;
    for (bool loop : {false, true}) {
      if (loop && slow) continue;
      for (bool warm : {false, true}) {
        nlohmann::json c = time_backend(name, series, warm, slow ? 1 : o.repetitions, loop);
        c["sweep_points"] = series.problems.size();
        cases.push_back(c);
      }
    }
  }
  nlohmann::json scaling = nlohmann::json::array();
  for (int n : {4, 8, 16, 32, 64, 128}) {
    const int steps = n <= 16 ? 100 : (n <= 32 ? 20 : (n <= 64 ? 8 : 4));
    const int sweeps = n <= 16 ? 2 : 1;
    const Series s = random_series(n, steps, 1000u + n);
    nlohmann::json row = time_sb02md(s, sweeps);
    row["n"] = n;
    scaling.push_back(row);
    for (const std::string& name : riccati_solver_names()) {
      if (slow_backend(name) && n > 8) continue;
      for (bool warm : {false, true}) {
        nlohmann::json c = time_backend(name, slow_backend(name) ? thinned(s, 20) : s, warm,
                                        slow_backend(name) ? 1 : sweeps);
        c["n"] = n;
        scaling.push_back(c);
      }
    }
  }
  nlohmann::json out;
  out["benchmark"] = "riccati";
  out["problem"] = data;
  out["samples"] = o.samples;
  out["repetitions"] = o.repetitions;
  out["settings"] =
      "per case: 'defaults' = RiccatiSettings{} (closed-loop eigenvalues and rcond estimated), "
      "'loop' = the SDRE controller's (sdre_loop_riccati_settings: neither)";
  out["version"] = kVersion;
  out["git"] = kGitRevision;
  out["cases"] = cases;
  out["scaling"] = scaling;
  if (o.json) {
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::cout << "paper SDRE sweep, " << o.samples << " samples x " << o.repetitions
            << " repetitions (median per solve)\n";
  for (const nlohmann::json& c : cases) {
    std::cout << "  " << c["backend"].get<std::string>() << " " << c["mode"].get<std::string>()
              << (c.contains("settings") ? " (" + c["settings"].get<std::string>() + ")" : "")
              << ": " << c["median_us"].get<double>() << " us, iterations "
              << c["iterations_median"].get<double>();
    if (c.contains("ratio_to_sb02md")) {
      std::cout << ", " << c["ratio_to_sb02md"].get<double>() << " x SB02MD (interleaved)";
    }
    std::cout << "\n";
  }
  std::cout << "scaling (random stabilisable problems)\n";
  for (const nlohmann::json& c : scaling) {
    std::cout << "  n=" << c["n"].get<int>() << " " << c["backend"].get<std::string>() << " "
              << c["mode"].get<std::string>() << ": " << c["median_us"].get<double>() << " us\n";
  }
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks: riccati, carex");
  bench->add_option("what", o->what, "Which benchmark: riccati (timings), carex (accuracy)")
      ->required();
  bench->add_flag("--json", o->json, "Print JSON");
  bench->add_option("--repetitions", o->repetitions, "Timed sweeps after one warm-up")
      ->capture_default_str();
  bench->add_option("--samples", o->samples, "dq2 samples of the sweep")->capture_default_str();
  bench->add_option(
      "--problem", o->data,
      std::string("Benchmark problem file (default: the shipped ") + kShippedProblem + ")");
  bench->callback([o] { run_bench(*o); });
}

}  // namespace sdre::cli
