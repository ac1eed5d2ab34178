#pragma once
// Versions of the numerical libraries this build links, recorded in every results file.
#include <map>
#include <string>

namespace sdre {

// Keys: "eigen", "sundials", "ipopt", "nlopt".
std::map<std::string, std::string> library_versions();

}  // namespace sdre
