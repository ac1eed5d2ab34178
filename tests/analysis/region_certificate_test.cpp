#include "analysis/region_certificate.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/bilinear_model.hpp"
#include "tests/support/test_arms.hpp"

namespace {
constexpr double kDeg = M_PI / 180.0;

sdre::BilinearModel paper_model() {
  const auto file = sdre::test::paper_arm_file(true);
  const sdre::ArmModel arm(file.parameters);
  return sdre::bilinear_approximation(arm, sdre::solve_operating_point(arm, file.operating_point));
}
const std::vector<std::string> kNames = {"dq_1", "dq_2", "dqdot_1", "dqdot_2"};
}  // namespace

TEST_CASE("region certificate: where ΔX < 0 holds and where it fails", "[certificate][region]") {
  const sdre::BilinearModel model = paper_model();
  sdre::CertificateEvaluator evaluator(model, 1e-3 * Eigen::MatrixXd::Identity(4, 4),
                                       10 * Eigen::MatrixXd::Identity(6, 6), "schur");
  SECTION("a box at rest around the operating point: ΔX < 0 everywhere") {
    const auto map = sdre::evaluate_region(
        evaluator, {{1, -10 * kDeg, 10 * kDeg, 11}, {3, -1 * kDeg, 1 * kDeg, 5}});
    CHECK(map.size() == 55);
    CHECK(map.unsolved == 0);
    CHECK(map.certified_fraction == 1.0);
    CHECK(map.worst_lambda_max < 0.0);
    CHECK(map.roa_level.has_value());
    CHECK(*map.roa_level == Approx(map.roa_boundary_level));  // limited by the box, not a violation
  }
  SECTION("fast motions of joint 2: Ẋ dominates and ΔX < 0 fails; the failing state is found") {
    const auto map = sdre::evaluate_region(
        evaluator, {{1, -90 * kDeg, 45 * kDeg, 28}, {3, -3000 * kDeg, 3000 * kDeg, 31}});
    CHECK(map.worst_lambda_max > 0.0);
    CHECK(map.certified_fraction < 1.0);
    CHECK(map.certified_fraction > 0.0);
    // The worst state reported is a grid state whose λ_max is the reported value.
    const auto p = evaluator.at(map.worst_lambda_state);
    REQUIRE(p.ok());
    CHECK(p.lambda_max == Approx(map.worst_lambda_max).epsilon(1e-12));
    CHECK(std::abs(map.worst_lambda_state[3]) > 100 * kDeg);  // at speed, not at rest
    // Every grid value is the pointwise certificate.
    for (std::size_t k : {0ul, 17ul, 400ul, map.size() - 1}) {
      const auto q = evaluator.at(map.state(k, 4));
      CHECK(map.lambda_max[k] == Approx(q.lambda_max).epsilon(1e-12));
    }
  }
}

TEST_CASE("region certificate: the paper's λ_max map over (Δq2, Δq2') is exact",
          "[certificate][region]") {
  const sdre::BilinearModel model = paper_model();
  const auto exact = sdre::map_exactness(model, {1, 3}, kNames);
  CHECK(exact.exact);
  CHECK_THAT(exact.reason,
             Catch::Contains("X depends on dq_2 only") && Catch::Contains("not a slice"));
  const auto slice = sdre::map_exactness(model, {1, 2}, kNames);
  CHECK(!slice.exact);
  CHECK_THAT(slice.reason, Catch::Contains("slice"));
  // And it is: ΔX does not change with the states off the axes.
  sdre::CertificateEvaluator evaluator(model, 1e-3 * Eigen::MatrixXd::Identity(4, 4),
                                       10 * Eigen::MatrixXd::Identity(6, 6), "schur");
  const auto a = evaluator.at(Eigen::Vector4d(0.0, -0.5, 0.0, 3.0));
  const auto b = evaluator.at(Eigen::Vector4d(0.2, -0.5, -4.0, 3.0));
  // ΔX is evaluated along each state's own closed loop; with X depending on Δq2 only and ẋ2 = Δq2',
  // ΔX depends on (Δq2, Δq2') alone.
  CHECK((a.DeltaX - b.DeltaX).norm() < 1e-12 * a.DeltaX.norm());
}

TEST_CASE("region certificate: the level is not set by the grid alone", "[certificate][region]") {
  // On the paper's box the violations reach close to the origin in a sliver at low speed, between
  // grid rows 500°/s apart here. An independent fine scan across it (Δq2 = -7°, Δq2' every
  // 0.25°/s) finds violating states whose V is far below the grid's smallest violating V.
  const sdre::BilinearModel model = paper_model();
  sdre::CertificateEvaluator evaluator(model, 1e-3 * Eigen::MatrixXd::Identity(4, 4),
                                       10 * Eigen::MatrixXd::Identity(6, 6), "schur");
  const auto map = sdre::evaluate_region(
      evaluator, {{1, -90 * kDeg, 45 * kDeg, 28}, {3, -3000 * kDeg, 10000 * kDeg, 27}});
  double scan_level = std::numeric_limits<double>::infinity();
  for (double speed = -60.0; speed <= 60.0; speed += 0.25) {
    const auto p = evaluator.at(Eigen::Vector4d(0.0, -7 * kDeg, 0.0, speed * kDeg));
    REQUIRE(p.ok());
    if (p.xDx >= 0.0) scan_level = std::min(scan_level, p.V);
  }
  REQUIRE(std::isfinite(scan_level));
  CHECK(map.roa_violation_level > 2 * scan_level);  // the grid alone: too large
  REQUIRE(map.roa_level.has_value());
  CHECK(*map.roa_level <= scan_level);  // the rays find the sliver
  CHECK(*map.roa_level == Approx(map.roa_ray_level));
  CHECK_THAT(map.roa_limited_by, Catch::Contains("ray"));
  CHECK(map.roa_rays == 1024);  // the boundary points of a 257 x 257 grid
}

TEST_CASE("region certificate: no level for a box without the origin", "[certificate][region]") {
  const sdre::BilinearModel model = paper_model();
  sdre::CertificateEvaluator evaluator(model, 1e-3 * Eigen::MatrixXd::Identity(4, 4),
                                       10 * Eigen::MatrixXd::Identity(6, 6), "schur");
  const auto map =
      sdre::evaluate_region(evaluator, {{1, 20 * kDeg, 45 * kDeg, 6}, {3, -1 * kDeg, 1 * kDeg, 5}});
  CHECK(map.certified_fraction == 1.0);  // ΔX < 0 on the whole box, yet
  CHECK_FALSE(map.roa_level.has_value());
  CHECK_THAT(map.roa_limited_by, Catch::Contains("does not contain the origin"));
}

TEST_CASE("region certificate: the origin on the box's boundary is no ray",
          "[certificate][region]") {
  // Δq2 in [0, 45]°: the origin is a corner of the finer grid the rays go to. Its ray is the
  // origin itself, where xᵀΔXx = 0 once read as a violation at V = 0: no level (review).
  const sdre::BilinearModel model = paper_model();
  sdre::CertificateEvaluator evaluator(model, 1e-3 * Eigen::MatrixXd::Identity(4, 4),
                                       10 * Eigen::MatrixXd::Identity(6, 6), "schur");
  const auto map = sdre::evaluate_region(
      evaluator, {{1, 0.0, 45 * kDeg, 21}, {3, -1000 * kDeg, 1000 * kDeg, 20}});
  REQUIRE(map.roa_level.has_value());
  CHECK(*map.roa_level > 0.0);
  CHECK(map.roa_rays == 1023);  // 1,024 boundary points less the origin
}
