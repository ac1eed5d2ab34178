// The Ipopt pieces (solvers/ipopt_nlp.hpp): the ipopt-lmi Riccati backend against the Schur
// backend and a closed form, the LMI margin of Delta X < 0 against -lambda_max and against CSDP,
// the box search on functions with known maxima, exceptions in callbacks, and concurrent solves
// from several threads against sequential ones.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "solvers/box_search.hpp"
#include "solvers/ipopt_nlp.hpp"
#include "solvers/lmi_margin.hpp"
#include "solvers/riccati_solver.hpp"
#include "tests/support/paper_sdre.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Care {
  MatrixXd A, B, Q, R;
};

// Random well-conditioned CAREs: entries of A and B in [-1, 1], Q = C C^T + 0.1 I, R = I.
Care random_care(int n, int m, unsigned seed) {
  std::srand(seed);
  Care c;
  c.A = MatrixXd::Random(n, n);
  c.B = MatrixXd::Random(n, m);
  const MatrixXd C = MatrixXd::Random(n, n);
  c.Q = C * C.transpose() + 0.1 * MatrixXd::Identity(n, n);
  c.R = MatrixXd::Identity(m, m);
  return c;
}

MatrixXd random_symmetric(int n, unsigned seed, double shift) {
  std::srand(seed);
  const MatrixXd M = MatrixXd::Random(n, n);
  MatrixXd S = M + M.transpose();
  S.diagonal().array() += shift;
  return S;
}

double lambda_max(const MatrixXd& S) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(S).eigenvalues().maxCoeff();
}

// t* = max t s.t. D + t I <= 0 by CSDP: in SDPA form min c^T y s.t. F1 y - F0 >= 0 with y = t,
// c = -1, F1 = -I, F0 = D. The solution file's first line is y.
double csdp_margin(const MatrixXd& D, const std::string& stem) {
  const int n = static_cast<int>(D.rows());
  const std::string problem = stem + ".dat-s", solution = stem + ".sol";
  {
    std::ofstream f(problem);
    f.precision(17);
    f << "1\n1\n" << n << "\n-1.0\n";
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j)
        if (D(i, j) != 0.0) f << "0 1 " << i + 1 << " " << j + 1 << " " << D(i, j) << "\n";
    for (int i = 0; i < n; ++i) f << "1 1 " << i + 1 << " " << i + 1 << " -1.0\n";
  }
  const std::string cmd = "csdp " + problem + " " + solution + " > " + stem + ".log 2>&1";
  const int rc = std::system(cmd.c_str());
  REQUIRE(rc == 0);
  std::ifstream s(solution);
  double y = std::nan("");
  s >> y;
  std::remove(problem.c_str());
  std::remove(solution.c_str());
  std::remove((stem + ".log").c_str());
  return y;
}

// The paper's SDRE as printed (data/benchmarks/nakayama2015-printed-sdre.json): B(dq2) = E + F2
// dq2.
using sdre::test::dq2_at;
using sdre::test::PaperSdre;
PaperSdre load_paper() { return sdre::test::load_paper_sdre(); }

}  // namespace

// From a cold start (the shift continuation) every one of these converges. Until the backend
// started Ipopt's multipliers at the KKT W of the start X, n = 6, m = 1 ended at Ipopt's iteration
// limit (and this test only asserted 9 of 10, plus the contract for the failure).
TEST_CASE("ipopt-lmi from a cold start matches the Schur backend on random well-conditioned CAREs",
          "[ipopt]") {
  auto schur = sdre::make_riccati_solver("schur");
  auto lmi = sdre::make_riccati_solver("ipopt-lmi");
  double worst = 0.0;
  for (int n = 2; n <= 6; ++n) {
    for (int m : {1, (n + 1) / 2}) {
      const Care c = random_care(n, m, 100u * n + m);
      const sdre::RiccatiResult rs = schur->solve({c.A, c.B, c.Q, c.R});
      REQUIRE(rs.ok());
      const sdre::RiccatiResult cold = lmi->solve({c.A, c.B, c.Q, c.R});
      INFO("n " << n << " m " << m << ": " << sdre::to_string(cold.status) << " " << cold.detail);
      REQUIRE(cold.ok());
      CHECK_FALSE(cold.warm_started);
      CHECK(cold.iterations > 0);
      CHECK(cold.closed_loop_eigenvalues.real().maxCoeff() < 0.0);
      worst = std::max(worst, (cold.X - rs.X).norm() / rs.X.norm());
    }
  }
  CHECK(worst <= 1e-7);
}

TEST_CASE("ipopt-lmi warm-started matches the Schur backend on random well-conditioned CAREs") {
  auto schur = sdre::make_riccati_solver("schur");
  auto lmi = sdre::make_riccati_solver("ipopt-lmi");
  REQUIRE(lmi->name() == "ipopt-lmi");
  double worst = 0.0;
  for (int n = 2; n <= 6; ++n) {
    for (int m : {1, (n + 1) / 2}) {
      const Care c = random_care(n, m, 100u * n + m);
      const sdre::RiccatiResult rs = schur->solve({c.A, c.B, c.Q, c.R});
      REQUIRE(rs.ok());
      // The previous sample's X, as in the SDRE loop: the solution of a nearby problem.
      const MatrixXd previous = schur->solve({c.A, 1.01 * c.B, c.Q, c.R}).X;
      const sdre::RiccatiResult warm = lmi->solve({c.A, c.B, c.Q, c.R}, previous);
      INFO("n " << n << " m " << m << ": " << sdre::to_string(warm.status) << " " << warm.detail);
      REQUIRE(warm.ok());
      CHECK(warm.warm_started);
      CHECK(warm.iterations > 0);
      CHECK(warm.closed_loop_eigenvalues.real().maxCoeff() < 0.0);
      worst = std::max(worst, (warm.X - rs.X).norm() / rs.X.norm());
    }
  }
  CHECK(worst <= 1e-7);
}

// The paper's stiff SDRE (||A|| 3e4, Q = 1e-3 I, R = 10 I; X has a position block of 0.3 and a
// velocity block of 1e-4): 16 samples of the dq2 sweep -90..45 deg, ends included, in order.
// ipopt-lmi cold at the first sample and at the last, warm from its own previous X in between;
// Newton-Kleinman warm from its own previous X. Before the balancing of the backend, ipopt-lmi
// failed every cold solve of the paper's problem and 26 of 40 warm ones (README_ipopt.md).
TEST_CASE("the three Riccati backends agree over the paper's dq2 sweep (ipopt-lmi cold and warm)",
          "[ipopt]") {
  const PaperSdre p = load_paper();
  auto schur = sdre::make_riccati_solver("schur");
  auto newton = sdre::make_riccati_solver("newton-kleinman");
  auto lmi = sdre::make_riccati_solver("ipopt-lmi");
  const int samples = 16;
  MatrixXd previous_lmi, previous_newton;
  double worst_lmi = 0.0, worst_newton = 0.0;
  for (int s = 0; s < samples; ++s) {
    const int k = static_cast<int>(std::lround(1999.0 * s / (samples - 1)));
    const double dq2 = dq2_at(k);
    const MatrixXd B = p.B(dq2);
    const sdre::RiccatiProblem problem{p.A, B, p.Q, p.R};
    const sdre::RiccatiResult rs = schur->solve(problem);
    REQUIRE(rs.ok());
    const bool cold = s == 0 || s == samples - 1;
    const sdre::RiccatiResult rl = cold ? lmi->solve(problem) : lmi->solve(problem, previous_lmi);
    const sdre::RiccatiResult rn =
        s == 0 ? newton->solve(problem) : newton->solve(problem, previous_newton);
    INFO("sample " << k << " (dq2 " << dq2 * 180.0 / M_PI << " deg), ipopt-lmi "
                   << (cold ? "cold" : "warm") << ": " << sdre::to_string(rl.status) << " "
                   << rl.detail);
    REQUIRE(rl.ok());
    REQUIRE(rn.ok());
    CHECK(rl.warm_started == !cold);
    CHECK(rl.iterations > 0);
    CHECK(rl.closed_loop_eigenvalues.real().maxCoeff() < 0.0);
    const double e = (rl.X - rs.X).norm() / rs.X.norm();
    INFO("ipopt-lmi vs schur " << e);
    CHECK(e <= 1e-7);
    worst_lmi = std::max(worst_lmi, e);
    worst_newton = std::max(worst_newton, (rn.X - rs.X).norm() / rs.X.norm());
    previous_lmi = rl.X;
    previous_newton = rn.X;
  }
  INFO("worst relative difference to schur: ipopt-lmi " << worst_lmi << ", newton-kleinman "
                                                        << worst_newton);
  CHECK(worst_lmi <= 1e-7);
  CHECK(worst_newton <= 1e-10);
}

TEST_CASE("ipopt-lmi solves the double integrator to its closed form") {
  // A = [[0, 1], [0, 0]], B = [0; 1], Q = I, R = 1: X = [[sqrt 3, 1], [1, sqrt 3]].
  MatrixXd A(2, 2), B(2, 1), R(1, 1), X(2, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  R << 1;
  X << std::sqrt(3.0), 1, 1, std::sqrt(3.0);
  const sdre::RiccatiResult r =
      sdre::make_riccati_solver("ipopt-lmi")->solve({A, B, MatrixXd::Identity(2, 2), R});
  REQUIRE(r.ok());
  CHECK((r.X - X).norm() <= 1e-9 * X.norm());
  CHECK(r.residual <= 1e-12);
  CHECK(r.seconds > 0.0);
}

TEST_CASE("ipopt-lmi reports Ipopt's failure as no convergence, in words, with NaN X") {
  sdre::RiccatiSettings s;
  s.max_iterations = 0;  // Ipopt max_iter = 10 * 0
  const Care c = random_care(3, 1, 5);
  const sdre::RiccatiResult r =
      sdre::make_riccati_solver("ipopt-lmi", s)->solve({c.A, c.B, c.Q, c.R});
  CHECK(r.status == sdre::RiccatiStatus::kNoConvergence);
  CHECK(r.detail.find("Ipopt: maximum number of iterations exceeded") != std::string::npos);
  CHECK(r.X.array().isNaN().all());
}

TEST_CASE("LMI margin equals -lambda_max on random symmetric matrices of both signs") {
  int feasible = 0, infeasible = 0;
  for (int n = 1; n <= 6; ++n) {
    for (double shift : {-2.0 * n, 0.0, 2.0 * n}) {
      const MatrixXd D = random_symmetric(n, 17u * n + static_cast<unsigned>(shift + 50), shift);
      const sdre::LmiMarginResult r = sdre::lmi_negativity_margin(D);
      INFO("n " << n << " shift " << shift << ": " << r.status);
      REQUIRE(r.solved);
      CHECK(std::abs(r.margin + lambda_max(D)) <= 1e-9 * D.norm());
      CHECK(r.feasible == (lambda_max(D) < 0.0));
      CHECK(r.constraint_violation <= 1e-10);
      // The certificate: -(D + t* I) = L L^T.
      MatrixXd m = D + r.factor * r.factor.transpose();
      m.diagonal().array() += r.margin;
      CHECK(m.norm() <= 1e-9 * D.norm());
      CHECK(r.iterations > 0);
      (r.feasible ? feasible : infeasible)++;
    }
  }
  CHECK(feasible >= 4);
  CHECK(infeasible >= 4);
  const sdre::LmiMarginResult zero = sdre::lmi_negativity_margin(MatrixXd::Zero(3, 3));
  CHECK(zero.solved);
  CHECK(std::abs(zero.margin) <= 1e-9);
  CHECK_FALSE(zero.feasible);
}

TEST_CASE("LMI margin certifies only what the factor proves, at a loose tolerance too") {
  // Ipopt stopped at tolerance 1e-3 leaves its constraint violated by about 6e-4 and t* off by as
  // much: t* came out positive for lambda_max = +1e-6 and +1e-4, which is no proof.
  sdre::LmiMarginSettings loose;
  loose.tolerance = 1e-3;
  for (double lambda : {1e-6, 1e-4}) {
    const MatrixXd D = Eigen::Vector3d(lambda, -1.0, -0.5).asDiagonal();
    const sdre::LmiMarginResult r = sdre::lmi_negativity_margin(D, loose);
    INFO("lambda_max " << lambda << ": margin " << r.margin << ", violation "
                       << r.constraint_violation << ", " << r.status);
    REQUIRE(r.solved);
    CHECK_FALSE(r.feasible);
  }
  // A margin far above the violation is still a proof at that tolerance.
  const MatrixXd negative = Eigen::Vector3d(-0.2, -1.0, -0.5).asDiagonal();
  const sdre::LmiMarginResult r = sdre::lmi_negativity_margin(negative, loose);
  REQUIRE(r.solved);
  CHECK(r.feasible);
  CHECK(std::abs(r.margin - 0.2) <= 5e-3);
}

TEST_CASE("LMI margin agrees with the CSDP SDP solver") {
  REQUIRE(std::system("command -v csdp > /dev/null 2>&1") == 0);  // scripts/install-deps
  for (int k = 0; k < 4; ++k) {
    const int n = 2 + k;
    const MatrixXd D = random_symmetric(n, 900u + k, k % 2 == 0 ? -3.0 : 1.0);
    const sdre::LmiMarginResult r = sdre::lmi_negativity_margin(D);
    REQUIRE(r.solved);
    const double t = csdp_margin(D, "lmi_margin_csdp_" + std::to_string(k));
    INFO("n " << n << ": Ipopt " << r.margin << ", CSDP " << t);
    CHECK(std::abs(r.margin - t) <= 1e-6 * std::max(1.0, std::abs(t)));
  }
}

TEST_CASE("LMI margin rejects inputs that are not a finite symmetric square matrix") {
  CHECK_THROWS_AS(sdre::lmi_negativity_margin(MatrixXd::Zero(2, 3)), std::invalid_argument);
  CHECK_THROWS_AS(sdre::lmi_negativity_margin(MatrixXd::Zero(0, 0)), std::invalid_argument);
  MatrixXd a(2, 2);
  a << 1, 2, 0, 1;
  CHECK_THROWS_AS(sdre::lmi_negativity_margin(a), std::invalid_argument);
  a << 1, std::nan(""), std::nan(""), 1;
  CHECK_THROWS_AS(sdre::lmi_negativity_margin(a), std::invalid_argument);
}

TEST_CASE("box search finds the global maximum of a sum of Gaussians, with and without gradient") {
  // Peaks of height 1 at a and 2 at b, width 0.5, 3 apart: the cross terms are exp(-36), so the
  // maxima are a and b to rounding; b is the global one.
  VectorXd a(2), b(2);
  a << -1.5, 0.0;
  b << 1.5, 0.5;
  const auto f = [&](const Eigen::Ref<const VectorXd>& x) {
    return std::exp(-(x - a).squaredNorm() / 0.25) + 2.0 * std::exp(-(x - b).squaredNorm() / 0.25);
  };
  const sdre::BoxGradient grad = [&](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> g) {
    g = -8.0 * std::exp(-(x - a).squaredNorm() / 0.25) * (x - a) -
        16.0 * std::exp(-(x - b).squaredNorm() / 0.25) * (x - b);
  };
  const VectorXd lo = VectorXd::Constant(2, -2.0), hi = VectorXd::Constant(2, 2.0);
  std::vector<VectorXd> starts(2);
  starts[0] = VectorXd::Constant(2, -1.2);  // in a's basin
  starts[1] = VectorXd::Constant(2, 1.2);   // in b's basin
  for (bool exact : {true, false}) {
    INFO((exact ? "exact gradient" : "finite differences"));
    const sdre::BoxSearchResult r =
        sdre::maximize_over_box(f, exact ? grad : sdre::BoxGradient{}, lo, hi, starts);
    REQUIRE(r.solved);
    CHECK(r.best_start == 1);
    CHECK((r.best_x - b).norm() <= 1e-6);
    CHECK(std::abs(r.best_value - 2.0) <= 1e-10);
    REQUIRE(r.starts.size() == 2);
    CHECK((r.starts[0].x - a).norm() <= 1e-6);
    CHECK(r.kkt_error <= 1e-6);
  }
}

TEST_CASE("box search finds a maximum on the boundary") {
  // f = -|x - c|^2 with c outside the box: the maximum is the projection of c onto the box.
  VectorXd c(3), lo(3), hi(3);
  c << 2.0, -0.3, -5.0;
  lo << -1.0, -1.0, -1.0;
  hi << 1.0, 1.0, 1.0;
  const auto f = [&](const Eigen::Ref<const VectorXd>& x) { return -(x - c).squaredNorm(); };
  const sdre::BoxSearchResult r =
      sdre::maximize_over_box(f, {}, lo, hi, sdre::box_random_starts(lo, hi, 3, 42));
  REQUIRE(r.solved);
  VectorXd expected(3);
  expected << 1.0, -0.3, -1.0;
  CHECK((r.best_x - expected).norm() <= 1e-6);
  CHECK((r.best_x.array() >= lo.array()).all());
  CHECK((r.best_x.array() <= hi.array()).all());
}

TEST_CASE("box search: exceptions in callbacks are recorded, never thrown through Ipopt") {
  const VectorXd lo = VectorXd::Constant(2, -1.0), hi = VectorXd::Constant(2, 1.0);
  const auto always = [](const Eigen::Ref<const VectorXd>&) -> double {
    throw std::runtime_error("model blew up");
  };
  const sdre::BoxSearchResult r =
      sdre::maximize_over_box(always, {}, lo, hi, {VectorXd::Zero(2), VectorXd::Constant(2, 0.5)});
  CHECK_FALSE(r.solved);
  CHECK(r.best_start == -1);
  for (const sdre::BoxStartResult& s : r.starts) {
    CHECK_FALSE(s.solved);
    CHECK(s.error == "model blew up");
  }
  // Throwing only in part of the box: the start that stays away from it still succeeds.
  const auto partly = [](const Eigen::Ref<const VectorXd>& x) -> double {
    if (x(0) > 0.0) throw std::runtime_error("outside the model's range");
    return -(x(0) + 0.5) * (x(0) + 0.5) - x(1) * x(1);
  };
  const sdre::BoxSearchResult p = sdre::maximize_over_box(
      partly, {}, lo, hi, {VectorXd::Constant(2, -0.8), VectorXd::Constant(2, 0.5)});
  CHECK(p.best_start == 0);
  CHECK(p.solved);
  CHECK(std::abs(p.best_x(0) + 0.5) <= 1e-6);
  CHECK_FALSE(p.starts[1].error.empty());
  CHECK_THROWS_AS(sdre::maximize_over_box(partly, {}, lo, hi, {}), std::invalid_argument);
  CHECK_THROWS_AS(sdre::maximize_over_box(partly, {}, lo, hi, {VectorXd::Constant(2, 3.0)}),
                  std::invalid_argument);
}

TEST_CASE("concurrent Ipopt solves from several threads equal sequential ones") {
  std::vector<MatrixXd> margins;
  margins.reserve(8);
  for (int k = 0; k < 8; ++k)
    margins.push_back(random_symmetric(3 + k % 3, 300u + k, k % 2 ? 1.0 : -4.0));
  const Care care = random_care(3, 2, 77);
  std::vector<double> sequential;
  sequential.reserve(margins.size());
  for (const MatrixXd& d : margins) sequential.push_back(sdre::lmi_negativity_margin(d).margin);
  const long lmi_before = sdre::ipopt_solve_count();
  const MatrixXd x_sequential =
      sdre::make_riccati_solver("ipopt-lmi")->solve({care.A, care.B, care.Q, care.R}).X;
  const long per_lmi = sdre::ipopt_solve_count() - lmi_before;  // the continuation's stages
  CHECK(per_lmi >= 1);

  const long before = sdre::ipopt_solve_count();
  constexpr int kThreads = 4;
  std::vector<std::vector<double>> got(kThreads);
  std::vector<MatrixXd> x(kThreads);
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (const MatrixXd& d : margins) got[t].push_back(sdre::lmi_negativity_margin(d).margin);
      x[t] = sdre::make_riccati_solver("ipopt-lmi")->solve({care.A, care.B, care.Q, care.R}).X;
    });
  }
  for (std::thread& th : threads) th.join();
  CHECK(sdre::ipopt_solve_count() - before ==
        kThreads * (static_cast<long>(margins.size()) + per_lmi));
  for (int t = 0; t < kThreads; ++t) {
    CHECK(got[t] == sequential);  // bitwise: the same serialised computation
    CHECK(x[t] == x_sequential);
  }
}
