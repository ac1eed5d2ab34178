#include "analysis/run_metrics.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>

namespace {

// Eleven samples 0.1 s apart, 2 joints and 2 tendons, every number chosen so that each metric of
// summary.json can be worked out by hand (the expected values below).
// first_error: e_1(0), 0 for a start on the target.
sdre::Trajectory hand_trajectory(double first_error = 1.0) {
  const double e1[11] = {first_error, 0.8, 0.6, 0.4, 0.2, 0.0, -0.1, -0.05, 0.01, 0.005, 0.001};
  const double e2[11] = {0.0, 0.5, 0.2, -0.3, 0.1, 0.05, 0.0, 0.0, 0.0, 0.0, 0.0};
  sdre::Trajectory trajectory;
  trajectory.joints = 2;
  trajectory.tendons = 2;
  for (int k = 0; k < 11; ++k) {
    sdre::TrajectorySample s;
    s.t = 0.1 * k;
    s.x = Eigen::Vector4d(e1[k], e2[k], 7.0, -7.0);  // the velocities are no joint errors
    s.u = Eigen::Vector2d(0.0, 0.0);
    s.elongation = Eigen::Vector2d(0.001 * k, 0.002 - 0.0005 * k);
    s.tension = Eigen::Vector2d(10.0 + k, k == 3 ? 50.0 : 5.0);
    s.slack_tendons = s.elongation(1) <= 0.0 ? 1 : 0;  // from k = 4 on
    s.out_of_range_tendons = (k == 2 || k == 9) ? 1 : 0;
    s.solve_us = k + 1.0;
    s.fallback = k == 5 || k == 6;
    s.residual = k == 5   ? 1.0  // a fallback's residual is not the solver's
                 : k == 6 ? std::numeric_limits<double>::quiet_NaN()
                          : 1e-15 * (k + 1);
    trajectory.samples.push_back(s);
  }
  return trajectory;
}

}  // namespace

TEST_CASE("run metrics: each of summary.json's numbers on a trajectory worked out by hand",
          "[metrics]") {
  const sdre::RunMetrics m = sdre::compute_run_metrics(hand_trajectory(), 0.02);
  // The band is 2 % of |e_1(0)| = 1; the last sample outside it is k = 7 (-0.05).
  REQUIRE(m.settling_time_s.has_value());
  CHECK(*m.settling_time_s == Approx(0.8).epsilon(1e-15));
  // Trapezoids of s_k = |e_1| + |e_2|: 0.1 (sum s - (s_0 + s_10) / 2) = 0.1 (4.316 - 0.5005).
  CHECK(m.iae == Approx(0.38155).epsilon(1e-13));
  // The same of t_k s_k: 0.1 (0.7535 - 0.0005).
  CHECK(m.itae == Approx(0.0753).epsilon(1e-13));
  // Joint 1 starts at +1 and reaches -0.1; joint 2 starts on target, so its -0.3 is no overshoot.
  CHECK(m.overshoot_deg == Approx(0.1 * 180.0 / std::numbers::pi).epsilon(1e-14));
  CHECK(m.peak_tension_N == 50.0);
  CHECK(m.min_elongation_m == Approx(-0.003).epsilon(1e-14));
  CHECK(m.max_elongation_m == Approx(0.01).epsilon(1e-14));
  CHECK(m.slack_samples == 7);
  CHECK(m.out_of_range_samples == 2);

  // Not settled when the last sample is outside the band.
  sdre::Trajectory late = hand_trajectory();
  sdre::TrajectorySample last;
  last.t = 1.1;
  last.x = Eigen::Vector4d(0.5, 0.0, 0.0, 0.0);
  last.u = Eigen::Vector2d::Zero();
  last.elongation = Eigen::Vector2d(0.001, 0.001);
  last.tension = Eigen::Vector2d(1.0, 1.0);
  late.samples.push_back(last);
  CHECK_FALSE(sdre::compute_run_metrics(late, 0.02).settling_time_s.has_value());

  // From the target itself (a velocity kick): the band is 2 % of the run's largest joint error,
  // |e_1| = 0.8 at k = 1, so 0.016; the last sample beyond it is k = 7 (-0.05). With the band of
  // no initial error (0), the run's last sample (0.001) was beyond it: never settled.
  const sdre::RunMetrics k = sdre::compute_run_metrics(hand_trajectory(0.0), 0.02);
  REQUIRE(k.settling_time_s.has_value());
  CHECK(*k.settling_time_s == Approx(0.8).epsilon(1e-15));
}

TEST_CASE("run metrics: the solver statistics worked out by hand", "[metrics]") {
  const sdre::SolverStatistics s = sdre::compute_solver_statistics(hand_trajectory());
  CHECK(s.solves == 11);
  CHECK(s.fallbacks == 2);
  // Solve times 1..11 us: the median is the 6th; the 99th percentile lies 0.9 of the way from
  // the 10th to the 11th (position 0.99 * 10 = 9.9, linear interpolation).
  CHECK(s.median_us == 6.0);
  CHECK(s.p99_us == Approx(10.9).epsilon(1e-15));
  // The largest residual of a sample that used its own solve (k = 10), not the fallbacks' 1.
  CHECK(s.max_residual == Approx(1.1e-14).epsilon(1e-15));
}
