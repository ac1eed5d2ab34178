#include "analysis/certificate_report.hpp"

#include "analysis/resources.hpp"

namespace sdre {

std::string certificate_report_script() { return find_resource("plots/certificate_report.py"); }

ReportResult write_certificate_report(const std::string& dir) {
  return detail::launch_report_script("plots/certificate_report.py", dir, "certificate.html",
                                      "certificate report");
}

}  // namespace sdre
