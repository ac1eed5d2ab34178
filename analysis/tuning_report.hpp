#pragma once
// The report of one `sdre tune`: DIR/tuning.html with the convergence of the study (best feasible
// settling time so far against evaluations), the trade-off between settling time and peak
// tension over every evaluation, and the baseline and tuned responses overlaid, drawn by
// analysis/plots/tuning_report.py from DIR/tuning.json and the verification run in DIR/best/.
//
// Like write_run_report, a failed report is a status, never an exception.
#include <string>

#include "analysis/report.hpp"

namespace sdre {

// Runs SDRE_SYSTEM_PYTHON on plots/tuning_report.py (see analysis/resources.hpp) DIR.
ReportResult write_tuning_report(const std::string& dir);

// The script write_tuning_report runs; throws std::runtime_error when no copy is found.
std::string tuning_report_script();

}  // namespace sdre
