#include "solvers/library_versions.hpp"

#include <sundials/sundials_config.h>

#include <Eigen/Core>

namespace sdre {

// Ipopt and NLopt are in the plugins (solvers/plugin.hpp), built in the same build: their
// versions are the ones CMake found for them (SDRE_IPOPT_VERSION, SDRE_NLOPT_VERSION), so that
// recording them loads neither.
std::map<std::string, std::string> library_versions() {
  return {
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
      {"sundials", SUNDIALS_VERSION},
      {"ipopt", SDRE_IPOPT_VERSION},
      {"nlopt", SDRE_NLOPT_VERSION},
  };
}

}  // namespace sdre
