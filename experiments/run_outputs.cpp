#include "experiments/run_outputs.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "sdre/version.hpp"
#include "solvers/library_versions.hpp"

namespace sdre {

void prepare_output_directory(const std::string& dir, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw std::invalid_argument("--out " + dir + ": exists and is not a directory");
    }
    if (!force && !fs::is_empty(dir, ec)) {  // with --force, no need to read the folder
      throw std::invalid_argument(
          "--out " + dir + ": exists and is not empty; pass --force to overwrite its results");
    }
  }
  fs::create_directories(dir, ec);
  if (ec)
    throw std::invalid_argument("--out " + dir + ": cannot be created (" + ec.message() + ")");
  // Permissions and a read-only file system, asked of the kernel in one call rather than by
  // creating a file and removing it again (three, each a metadata write on ext4).
  if (::access(dir.c_str(), W_OK) != 0) {
    throw std::invalid_argument("--out " + dir + ": is not writable (" + std::strerror(errno) +
                                ")");
  }
}

void remove_earlier_report(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path folder(dir);
  ::unlink((folder / "report.html").c_str());  // a missing one is fine
  std::error_code ec;
  if (fs::is_directory(folder / "figures", ec)) fs::remove_all(folder / "figures", ec);
}

std::vector<std::string> earlier_controller_folders(const std::string& dir,
                                                    const ExperimentConfig& config) {
  namespace fs = std::filesystem;
  std::vector<std::string> candidates;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!it->is_directory(ec)) continue;
    const bool in_this_run = std::any_of(config.controllers.begin(), config.controllers.end(),
                                         [&](const ControllerConfig& c) { return c.name == name; });
    if (!in_this_run && fs::is_regular_file(it->path() / "trajectory.csv", ec))
      candidates.push_back(name);
  }
  if (candidates.empty()) return candidates;  // the usual case: summary.json is not read
  // Only what the earlier run's summary.json names as its controllers is sdre's to remove: a
  // folder of the researcher's own with a trajectory.csv in it stays.
  std::vector<std::string> listed;
  try {
    std::ifstream in(fs::path(dir) / "summary.json");
    const nlohmann::json summary = nlohmann::json::parse(in);
    for (const nlohmann::json& c : summary.at("controllers")) {
      const std::string name = c.at("name").get<std::string>();
      if (std::find(candidates.begin(), candidates.end(), name) != candidates.end())
        listed.push_back(name);
    }
  } catch (const std::exception&) {
    return {};  // no readable earlier summary: nothing is known to be sdre's
  }
  return listed;
}

std::string remove_folders(const std::string& dir, const std::vector<std::string>& names) {
  std::string failures;
  for (const std::string& name : names) {
    std::error_code ec;
    std::filesystem::remove_all(std::filesystem::path(dir) / name, ec);
    if (ec) failures += (failures.empty() ? "" : "; ") + name + ": " + ec.message();
  }
  return failures;
}

std::string trajectory_csv_path(const std::string& dir, const std::string& controller) {
  const std::filesystem::path sub = std::filesystem::path(dir) / controller;
  std::filesystem::create_directories(sub);
  return (sub / "trajectory.csv").string();
}

namespace {
nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json run_summary(const ExperimentConfig& config, const std::vector<ControllerRun>& runs,
                           RunStatus status, const std::string& reason) {
  nlohmann::json controllers = nlohmann::json::array();
  for (const ControllerRun& run : runs) {
    const RunMetrics& m = run.metrics;
    const SolverStatistics& s = run.solver;
    const OdeStatistics& i = run.integrator;
    const double samples =
        static_cast<double>(std::max<std::size_t>(1, run.trajectory.samples.size()));
    controllers.push_back({
        {"name", run.config.name},
        {"kind", to_string(run.config.kind)},
        {"backend", run.config.backend},
        {"status", to_string(run.status)},
        {"reason", run.reason},
        {"samples", run.trajectory.samples.size()},
        {"trajectory", run.config.name + "/trajectory.csv"},
        {"metrics",
         {{"settling_time_s", optional_number(m.settling_time_s)},
          {"iae", m.iae},
          {"itae", m.itae},
          {"overshoot_deg", m.overshoot_deg},
          {"peak_tension_N", m.peak_tension_N},
          {"min_elongation_m", m.min_elongation_m},
          {"max_elongation_m", m.max_elongation_m},
          {"slack_samples", m.slack_samples},
          {"out_of_range_samples", m.out_of_range_samples}}},
        {"solver",
         {{"backend", run.config.backend},
          {"median_us", s.median_us},
          {"p99_us", s.p99_us},
          {"max_residual", s.max_residual},
          {"fallbacks", s.fallbacks},
          {"solves", s.solves},
          {"first_fallback", run.first_fallback}}},
        {"integrator",
         {{"steps", i.steps},
          {"rhs_evaluations", i.rhs_evaluations + i.rhs_evaluations_jacobian},
          {"jacobian_evaluations", i.jacobian_evaluations},
          {"error_test_failures", i.error_test_failures},
          {"nonlinear_convergence_failures", i.nonlinear_convergence_failures},
          {"root_events", i.root_events}}},
        {"timing",
         {{"total_s", run.timing.total_s},
          {"cpu", run.timing.cpu},
          {"per_sample_us",
           {{"solve", 1e6 * run.timing.solve_s / samples},
            {"integrate", 1e6 * run.timing.integrate_s / samples},
            {"record", 1e6 * run.timing.record_s / samples}}}}},
    });
  }
  nlohmann::json versions = library_versions();
  versions["sdre"] = kVersion;
  return {{"status", to_string(status)},   {"reason", reason},
          {"experiment", config.resolved}, {"versions", versions},
          {"git_revision", kGitRevision},  {"controllers", controllers}};
}

nlohmann::json write_run_outputs(const std::string& dir, const ExperimentConfig& config,
                                 const std::vector<ControllerRun>& runs, RunStatus status,
                                 const std::string& reason) {
  namespace fs = std::filesystem;
  for (const ControllerRun& run : runs) {
    if (run.csv_written) continue;
    run.trajectory.write_csv(trajectory_csv_path(dir, run.config.name));
  }
  nlohmann::json summary = run_summary(config, runs, status, reason);
  write_file_atomically((fs::path(dir) / "summary.json").string(), summary.dump(2) + "\n");
  return summary;
}

}  // namespace sdre
