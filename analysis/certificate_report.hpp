#pragma once
// The report of one `sdre certify`: the stability certificate of Theorem 2.1 (ΔX < 0, eq. 5,
// V = xᵀX(x)x, V̇ = xᵀΔX(x)x) in figures and words, drawn by
// analysis/plots/certificate_report.py from DIR/certificate.json into DIR/figures/*.{png,svg}
// and a self-contained DIR/certificate.html.
//
// Like the run report, a failed report is a status, never an exception: the certificate data is
// valid whatever happens to the plots.
#include <string>

#include "analysis/report.hpp"

namespace sdre {

// Runs SDRE_SYSTEM_PYTHON on plots/certificate_report.py (analysis/resources.hpp) with dir as its
// only argument (no shell). ok when dir/certificate.html was written; message is the script's
// stderr otherwise (it names the file and key when certificate.json is missing or garbled).
ReportResult write_certificate_report(const std::string& dir);

// The script write_certificate_report runs; throws std::runtime_error when no copy is found.
std::string certificate_report_script();

}  // namespace sdre
