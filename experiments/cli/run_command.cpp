// `sdre run EXPERIMENT.yaml --out DIR [--force]`: every controller of the experiment in the
// sampled-data loop, the trajectories, summary.json and the report.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>

#include "analysis/report.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/program.hpp"
#include "experiments/experiment_runner.hpp"
#include "experiments/run_outputs.hpp"
#include "solvers/riccati_solver.hpp"

namespace sdre::cli {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void request_stop(int) { g_stop.store(true); }

struct RunCommandOptions {
  std::string experiment;
  std::string out;
  bool force = false;
  bool quiet = false;
  bool no_report = false;
  bool certificate = false;
};

void run(const RunCommandOptions& options) {
  const ExperimentConfig config = load_experiment_file(options.experiment);
  for (const ControllerConfig& controller : config.controllers) {
    if (riccati_solver_uses_plugin(controller.backend))
      need_plugins("the " + controller.backend + " backend of controller " + controller.name);
  }
  const ExperimentSetup setup = make_experiment_setup(config);  // before the folder: its errors
  prepare_output_directory(options.out, options.force);         // leave nothing behind
  // Read before the new summary.json replaces the earlier one, removed once the run is written.
  const std::vector<std::string> stale =
      options.force ? earlier_controller_folders(options.out, config) : std::vector<std::string>{};

  g_stop.store(false);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  RunOptions run_options;
  run_options.progress = !options.quiet && isatty(STDERR_FILENO);
  run_options.stop = &g_stop;
  run_options.certificate = options.certificate;

  std::vector<ControllerRun> runs;
  RunStatus status = RunStatus::kComplete;
  std::string reason;
  for (const ControllerConfig& controller : config.controllers) {
    run_options.csv_path = trajectory_csv_path(options.out, controller.name);
    runs.push_back(run_controller(config, setup, controller, run_options));
    const ControllerRun& last = runs.back();
    if (last.status == RunStatus::kInterrupted) {
      status = RunStatus::kInterrupted;
      reason = last.config.name + ": " + last.reason;
      break;
    }
    if (last.status == RunStatus::kFailed && status == RunStatus::kComplete) {
      status = RunStatus::kFailed;
      reason = last.config.name + ": " + last.reason;
    }
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  write_run_outputs(options.out, config, runs, status, reason);
  if (options.force) {  // what an earlier run left would sit beside the new summary.json
    const std::string failures = remove_folders(options.out, stale);
    if (!failures.empty()) std::cerr << "sdre: warning: could not remove " << failures << "\n";
    remove_earlier_report(options.out);
  }
  // The data is on disk; a report that cannot be drawn is a warning, not a failed run.
  std::string report_line;
  if (!options.no_report) {
    const ReportResult report = write_run_report(options.out);
    report_line =
        report.ok ? "report:  " + report.html_path : "report:  not written: " + report.message;
  }

  if (!options.quiet) {
    for (const ControllerRun& r : runs) {
      std::cout << r.config.name << " (" << to_string(r.config.kind) << ", " << r.config.backend
                << "): " << to_string(r.status);
      if (r.metrics.settling_time_s) {
        std::cout << ", settles in " << *r.metrics.settling_time_s << " s";
      } else {
        std::cout << ", does not settle";
      }
      std::cout << ", peak tension " << r.metrics.peak_tension_N << " N, " << r.solver.fallbacks
                << " fallbacks";
      if (!r.reason.empty()) std::cout << "\n  " << r.reason;
      std::cout << "\n";
    }
    for (const std::string& name : stale) {
      if (std::filesystem::exists(std::filesystem::path(options.out) / name)) continue;
      std::cout << "removed: " << options.out << "/" << name
                << "/ (a controller of the earlier run)\n";
    }
    std::cout << "results: " << options.out << "/summary.json\n";
    if (!report_line.empty()) std::cout << report_line << "\n";
  }
  if (status != RunStatus::kComplete)
    throw CommandFailure("run " + to_string(status) + ": " + reason);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<RunCommandOptions>();
  CLI::App* cmd =
      app.add_subcommand("run", "Run an experiment's controllers in the sampled-data loop");
  cmd->add_option("experiment", options->experiment, "Experiment file (YAML)")->required();
  cmd->add_option("--out", options->out, "Output directory")->required();
  cmd->add_flag("--force", options->force, "Overwrite the results in an existing output directory");
  cmd->add_flag("--quiet", options->quiet, "No progress or summary on the terminal");
  cmd->add_flag("--certificate", options->certificate,
                "Also record Vdot (plant), xDx and lambda_max(DeltaX) (model) per sample");
  cmd->add_flag("--no-report", options->no_report,
                "Write the data only, no figures or report.html");
  cmd->callback([options] { run(*options); });
}

}  // namespace sdre::cli
