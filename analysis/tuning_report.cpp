#include "analysis/tuning_report.hpp"

#include "analysis/resources.hpp"

namespace sdre {

std::string tuning_report_script() { return find_resource("plots/tuning_report.py"); }

ReportResult write_tuning_report(const std::string& dir) {
  return detail::launch_report_script("plots/tuning_report.py", dir, "tuning.html",
                                      "tuning report");
}

}  // namespace sdre
