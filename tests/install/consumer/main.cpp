// A program built against an installed sdre (tests/install): the paper's arm through the
// operating point and the bilinear model, the CARE at the operating point solved by the backends
// of the registry and checked (ipopt-lmi through the installed plugin), and the shipped files
// found in the install's share tree.
// Usage: sdre_consumer SHARE_DIR, where SHARE_DIR is the share/sdre the files must come from.
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "analysis/resources.hpp"
#include "core/bilinear_model.hpp"
#include "experiments/arm_file.hpp"
#include "sdre/version.hpp"
#include "solvers/riccati_solver.hpp"

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  std::cout << (ok ? "ok:     " : "FAILED: ") << what << "\n";
  if (!ok) ++failures;
}

std::string scientific(double value) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(2) << value;
  return out.str();
}

bool same_file(const std::string& a, const std::filesystem::path& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: sdre_consumer SHARE_DIR\n";
    return 2;
  }
  const std::filesystem::path share = argv[1];
  std::cout << "sdre " << sdre::kVersion << " (git " << sdre::kGitRevision << ")\n";
  try {
    const std::string arm_path = sdre::find_resource("data/arms/nakayama2015-printed.yaml");
    check(same_file(arm_path, share / "data/arms/nakayama2015-printed.yaml"),
          "the arm file is found in the install: " + arm_path);
    const std::string script = sdre::find_resource("plots/run_report.py");
    check(same_file(script, share / "plots/run_report.py"),
          "the report script is found in the install: " + script);

    const sdre::ArmFile file = sdre::load_arm_file(arm_path);
    const sdre::ArmModel arm(file.parameters);
    const sdre::OperatingPoint op = sdre::solve_operating_point(arm, file.operating_point);
    const sdre::BilinearModel model = sdre::bilinear_approximation(arm, op);
    const int n = model.state_size();
    const int m = model.input_size();
    check(n == 2 * arm.joints() && m == arm.tendons(),
          "bilinear model of " + std::to_string(arm.joints()) + " joints, " +
              std::to_string(arm.tendons()) + " tendons");

    const Eigen::MatrixXd q = 1e-3 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd r = 10.0 * Eigen::MatrixXd::Identity(m, m);
    for (const char* backend : {"schur", "newton-kleinman"}) {
      const auto solver = sdre::make_riccati_solver(backend);
      const sdre::RiccatiResult result = solver->solve({model.a(), model.e(), q, r});
      const bool stable = result.closed_loop_eigenvalues.size() == n &&
                          (result.closed_loop_eigenvalues.real().array() < 0.0).all();
      check(result.ok() && result.residual < 1e-10 && result.X.isApprox(result.X.transpose()) &&
                stable,
            std::string(backend) + ": residual " + scientific(result.residual) +
                " < 1e-10, X symmetric, A - B K Hurwitz");
    }

    // The Ipopt plugin, found in PREFIX/lib/sdre from PREFIX/bin (solvers/plugin.hpp, rule 2).
    const sdre::RiccatiResult schur =
        sdre::make_riccati_solver("schur")->solve({model.a(), model.e(), q, r});
    const sdre::RiccatiResult lmi =
        sdre::make_riccati_solver("ipopt-lmi")->solve({model.a(), model.e(), q, r});
    const double difference = (lmi.X - schur.X).norm() / schur.X.norm();
    check(lmi.ok() && difference < 1e-6, "ipopt-lmi (the installed Ipopt plugin): X within " +
                                             scientific(difference) + " of schur's");

    bool threw = false;
    try {
      sdre::make_riccati_solver("no-such-backend");
    } catch (const std::invalid_argument&) {
      threw = true;
    }
    check(threw, "an unknown backend is an error");

    setenv(sdre::kShareDirVariable, "/nonexistent/share/sdre", 1);
    std::string message;
    try {
      sdre::find_resource("plots/run_report.py");
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
    unsetenv(sdre::kShareDirVariable);
    check(message.find("SDRE_SHARE_DIR=/nonexistent/share/sdre") != std::string::npos,
          "a wrong SDRE_SHARE_DIR is an error naming it");
  } catch (const std::exception& e) {
    std::cout << "FAILED: " << e.what() << "\n";
    return 1;
  }
  return failures == 0 ? 0 : 1;
}
