#include "analysis/tuning_report.hpp"

#include <filesystem>

namespace sdre {

std::string tuning_report_script() {
  return (std::filesystem::path(SDRE_SOURCE_DIR) / "analysis" / "plots" / "tuning_report.py")
      .string();
}

ReportResult write_tuning_report(const std::string& dir) {
  return detail::launch_report_script(tuning_report_script(), dir, "tuning.html", "tuning report");
}

}  // namespace sdre
