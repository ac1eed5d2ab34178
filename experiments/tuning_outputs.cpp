#include "experiments/tuning_outputs.hpp"

#include <filesystem>

#include "analysis/tuning_report.hpp"
#include "experiments/experiment_runner.hpp"
#include "experiments/run_outputs.hpp"
#include "sdre/version.hpp"
#include "solvers/library_versions.hpp"

namespace sdre {

namespace {

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json verified_run(const TuningStudyConfig& study, const ControllerRun& run) {
  const bool ok = run.status == RunStatus::kComplete && run.solver.fallbacks == 0;
  nlohmann::json constraints = nlohmann::json::object();
  bool all = ok;
  for (const ConstraintValue& c : evaluate_constraints(study, run.trajectory)) {
    const bool satisfied = ok && c.satisfied();
    all = all && satisfied;
    constraints[c.name] = {
        {"value", optional_json(c.value)}, {"limit", c.limit}, {"satisfied", satisfied}};
  }
  return {{"status", to_string(run.status)},
          {"reason", run.reason},
          {"fallbacks", run.solver.fallbacks},
          {"settling_time_s", optional_json(run.metrics.settling_time_s)},
          {"itae", run.metrics.itae},
          {"peak_tension_N", run.metrics.peak_tension_N},
          {"constraints", constraints},
          {"all_constraints_satisfied", all}};
}

}  // namespace

TuningOutputs write_tuning_outputs(const std::string& dir, const TuningStudyConfig& study,
                                   const TuningResult& result, bool reports) {
  namespace fs = std::filesystem;
  TuningOutputs out;
  fs::create_directories(dir);
  nlohmann::json versions = library_versions();
  versions["sdre"] = kVersion;
  auto write_json = [&](const nlohmann::json& verification) {
    out.tuning = tuning_json(study, result, verification);
    out.tuning["versions"] = versions;
    out.tuning["git_revision"] = kGitRevision;
    write_file_atomically((fs::path(dir) / "tuning.json").string(), out.tuning.dump(2) + "\n");
  };
  write_json(nullptr);  // the history is safe on disk before anything else runs
  if (result.history.empty()) return out;

  const std::size_t best = result.best.value_or(result.least_violating);
  const TuningEvaluation& chosen = result.history[best];
  const ControllerConfig tuned = controller_at(study, chosen.x);
  const std::string yaml_path = (fs::path(dir) / "best.yaml").string();
  write_file_atomically(yaml_path, best_experiment_yaml(study, tuned));

  const ExperimentConfig config = load_experiment_file(yaml_path);
  const ExperimentSetup setup = make_experiment_setup(config);
  std::vector<ControllerRun> runs;
  RunStatus status = RunStatus::kComplete;
  std::string reason;
  for (const ControllerConfig& c : config.controllers) {
    runs.push_back(run_controller(config, setup, c));
    if (runs.back().status != RunStatus::kComplete && status == RunStatus::kComplete) {
      status = runs.back().status;
      reason = c.name + ": " + runs.back().reason;
    }
  }
  const std::string run_dir = (fs::path(dir) / "best").string();
  fs::create_directories(run_dir);
  write_run_outputs(run_dir, config, runs, status, reason);

  const StateOutcome& study_tuned = chosen.states.front();
  const StateOutcome& study_baseline = result.history.front().states.front();
  const bool reproduces = runs[0].metrics.settling_time_s == study_tuned.settling_time_s &&
                          runs[0].metrics.itae == study_tuned.itae &&
                          runs[1].metrics.settling_time_s == study_baseline.settling_time_s &&
                          runs[1].metrics.itae == study_baseline.itae;
  nlohmann::json verification = {{"experiment", "best.yaml"},
                                 {"run", "best/summary.json"},
                                 {"chosen", result.best ? "best feasible" : "least violating"},
                                 {"evaluation", best},
                                 {"tuned", verified_run(study, runs[0])},
                                 {"baseline", verified_run(study, runs[1])},
                                 {"reproduces_study", reproduces}};
  if (runs[0].metrics.settling_time_s && runs[1].metrics.settling_time_s) {
    verification["speedup"] = *runs[1].metrics.settling_time_s / *runs[0].metrics.settling_time_s;
  }
  write_json(verification);

  if (reports) {
    out.run_report = write_run_report(run_dir);
    out.tuning_report = write_tuning_report(dir);
  }
  return out;
}

}  // namespace sdre
