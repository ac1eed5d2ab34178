#include "solvers/ipopt_nlp.hpp"

#include "solvers/detail/plugin_api.hpp"
#include "solvers/plugin.hpp"

namespace sdre {
namespace {

// Opened on first use: a process that solves no NLP never loads Ipopt and MUMPS.
const detail::IpoptPlugin& plugin() {
  static const auto* table = static_cast<const detail::IpoptPlugin*>(
      detail::load_plugin(detail::kIpoptPluginFile, detail::kIpoptPluginEntry,
                          "the ipopt-lmi Riccati backend and the margins of sdre certify (Ipopt)"));
  return *table;
}

}  // namespace

void require_ipopt() { plugin(); }

IpoptOutcome solve_with_ipopt(SmoothNlp& nlp, const IpoptOptions& options) {
  return plugin().solve(nlp, options);
}

std::string ipopt_status_words(int status_code) { return plugin().status_words(status_code); }

long ipopt_solve_count() { return plugin().solve_count(); }

}  // namespace sdre
