#include "solvers/library_versions.hpp"

#include <IpoptConfig.h>
#include <sundials/sundials_config.h>

#include <Eigen/Core>
#include <nlopt.hpp>

namespace sdre {

std::map<std::string, std::string> library_versions() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);
  return {
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
      {"sundials", SUNDIALS_VERSION},
      {"ipopt", IPOPT_VERSION},
      {"nlopt", std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix)},
  };
}

}  // namespace sdre
