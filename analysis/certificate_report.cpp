#include "analysis/certificate_report.hpp"

#include <filesystem>

namespace sdre {

std::string certificate_report_script() {
  return (std::filesystem::path(SDRE_SOURCE_DIR) / "analysis" / "plots" / "certificate_report.py")
      .string();
}

ReportResult write_certificate_report(const std::string& dir) {
  return detail::launch_report_script(certificate_report_script(), dir, "certificate.html",
                                      "certificate report");
}

}  // namespace sdre
