#pragma once
// The files of a run directory: <name>/trajectory.csv per controller and summary.json, each
// written atomically. summary.json records the resolved configuration, the library versions and
// the git revision; timings live under "timing" keys so that comparisons can skip them.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/experiment_runner.hpp"

namespace sdre {

// Creates `dir`; an existing non-empty directory is an error unless `force` (then the files of
// this run are replaced). Throws std::invalid_argument naming the directory.
void prepare_output_directory(const std::string& dir, bool force);

nlohmann::json run_summary(const ExperimentConfig& config, const std::vector<ControllerRun>& runs,
                           RunStatus status, const std::string& reason);

// With --force: removes the report.html and figures/ of an earlier run in `dir`, which would
// otherwise describe other results than the new summary.json (a report drawn after it is new).
void remove_earlier_report(const std::string& dir);

// With --force, before the run: the folders of `dir` that an earlier run's summary.json lists
// as its controllers (each with a trajectory.csv) and that are not controllers of `config`,
// which the new summary.json will not list. Other files and folders are none of sdre's.
std::vector<std::string> earlier_controller_folders(const std::string& dir,
                                                    const ExperimentConfig& config);
// Removes dir/<name> for each name; returns what failed, in words (empty: all removed).
std::string remove_folders(const std::string& dir, const std::vector<std::string>& names);

// DIR/<controller>/trajectory.csv, its folder created (std::filesystem::filesystem_error if it
// cannot be).
std::string trajectory_csv_path(const std::string& dir, const std::string& controller);

// Writes every controller's trajectory that the run did not write already
// (ControllerRun::csv_written) and summary.json, atomically; returns the summary.
nlohmann::json write_run_outputs(const std::string& dir, const ExperimentConfig& config,
                                 const std::vector<ControllerRun>& runs, RunStatus status,
                                 const std::string& reason);

}  // namespace sdre
