// `sdre tune STUDY.yaml --out DIR [--force] [--threads N]`: a Q/R tuning study with NLopt (see
// experiments/tuning_study.hpp), its verification run and its report.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>

#include "experiments/cli/commands.hpp"
#include "experiments/cli/program.hpp"
#include "experiments/run_outputs.hpp"
#include "experiments/tuning_outputs.hpp"
#include "experiments/tuning_study.hpp"

namespace sdre::cli {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void request_tune_stop(int) { g_stop.store(true); }

struct TuneCommandOptions {
  std::string study;
  std::string out;
  bool force = false;
  bool quiet = false;
  bool no_report = false;
  int threads = 0;
};

std::string seconds_text(const nlohmann::json& v) {
  return v.is_number() ? std::to_string(v.get<double>()) + " s" : "not settled";
}

void tune(const TuneCommandOptions& options) {
  need_plugins("sdre tune (NLopt)");  // before the study file: its algorithms are checked by NLopt
  const TuningStudyConfig study = load_tuning_study(options.study);
  prepare_output_directory(options.out, options.force);

  g_stop.store(false);
  std::signal(SIGINT, request_tune_stop);
  std::signal(SIGTERM, request_tune_stop);
  TuningOptions tuning_options;
  tuning_options.threads = options.threads;
  tuning_options.stop = &g_stop;
  tuning_options.progress = !options.quiet && isatty(STDERR_FILENO);
  const TuningResult result = run_tuning_study(study, tuning_options);
  // The verification runs to the end: a second Ctrl-C ends the process (the history is on disk
  // by then).
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const TuningOutputs outputs =
      write_tuning_outputs(options.out, study, result, !options.no_report);

  const nlohmann::json& j = outputs.tuning;
  if (!options.quiet) {
    std::cout << "study " << result.status << ": " << result.history.size() << " evaluations in "
              << result.seconds << " s on " << result.threads << " threads\n";
    if (j.contains("best")) {
      std::cout << "baseline: settles in " << seconds_text(j["baseline"]["settling_time_s"])
                << (j["baseline"]["feasible"].get<bool>() ? " (feasible)" : " (infeasible)")
                << "\n";
      std::cout << (result.best ? "best:     settles in " : "least violating (no feasible point): ")
                << seconds_text(j["best"]["settling_time_s"]);
      if (!result.best)
        std::cout << ", binding: " << j["best"]["binding_constraint"].get<std::string>();
      std::cout << "\n";
    }
    if (j.contains("verification")) {
      const auto& v = j["verification"];
      std::cout << "verification (best.yaml): tuned " << seconds_text(v["tuned"]["settling_time_s"])
                << ", baseline " << seconds_text(v["baseline"]["settling_time_s"]);
      if (v.contains("speedup")) std::cout << ", speed-up " << v["speedup"].get<double>() << "x";
      std::cout << "; constraints "
                << (v["tuned"]["all_constraints_satisfied"].get<bool>() ? "all met" : "NOT all met")
                << "; reproduces the study: " << (v["reproduces_study"].get<bool>() ? "yes" : "NO")
                << "\n";
    }
    std::cout << "results: " << options.out << "/tuning.json\n";
    if (!options.no_report) {
      std::cout << "report:  "
                << (outputs.tuning_report.ok ? outputs.tuning_report.html_path
                                             : "not written: " + outputs.tuning_report.message)
                << "\n";
    }
  }
  if (result.status != "complete")
    throw CommandFailure("tune interrupted; the history so far is in " + options.out +
                         "/tuning.json");
}

}  // namespace

void add_tune_command(CLI::App& app) {
  auto options = std::make_shared<TuneCommandOptions>();
  CLI::App* cmd = app.add_subcommand("tune", "Tune an experiment's Q and R weights with NLopt");
  cmd->add_option("study", options->study, "Study file (YAML)")->required();
  cmd->add_option("--out", options->out, "Output directory")->required();
  cmd->add_option("--threads", options->threads, "Threads (default: the study's, 0 = all cores)");
  cmd->add_flag("--force", options->force, "Overwrite the results in an existing output directory");
  cmd->add_flag("--quiet", options->quiet, "No progress or summary on the terminal");
  cmd->add_flag("--no-report", options->no_report, "Write the data only, no figures or HTML");
  cmd->callback([options] { tune(*options); });
}

}  // namespace sdre::cli
