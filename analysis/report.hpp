#pragma once
// The report of one `sdre run`: figures in the style of the paper's figs. 4-10 and a
// self-contained report.html, drawn by analysis/plots/run_report.py from what the run wrote
// (RUN_DIR/summary.json and each controller's trajectory.csv).
//
// A failed report is a status, never an exception: the run's data is valid whatever happens to
// the plots, so a caller records `message` and carries on.
#include <string>

namespace sdre {

struct ReportResult {
  bool ok = false;        // report.html was written
  std::string html_path;  // RUN_DIR/report.html (empty unless ok)
  std::string message;    // the script's stderr: why it failed, or warnings when ok
};

// Runs SDRE_SYSTEM_PYTHON on plots/run_report.py (found by locate_resource, analysis/resources.hpp)
// with run_dir as its
// only argument (no shell, so no path needs quoting). Writes run_dir/figures/*.{png,svg} and
// run_dir/report.html.
ReportResult write_run_report(const std::string& run_dir);

// The script write_run_report runs; throws std::runtime_error when no copy is found.
std::string run_report_script();

// text with & < > " ' replaced by character references, safe in HTML text and attribute values.
std::string html_escape(const std::string& text);

namespace detail {

// The launcher every report shares (run, certificate, tuning) (defined in report.cpp): finds
// script_name (e.g. "plots/run_report.py") with locate_resource, runs SDRE_SYSTEM_PYTHON on it
// with dir as its argument via posix_spawn, then checks that
// dir/html_name exists (an earlier one is removed before the script runs, so it is this run's).
// Messages that are not the script's own start with "<prefix>: ". Never throws.
ReportResult launch_report_script(const std::string& script_name, const std::string& dir,
                                  const std::string& html_name, const std::string& prefix) noexcept;

}  // namespace detail

}  // namespace sdre
