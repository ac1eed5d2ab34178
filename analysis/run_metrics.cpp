#include "analysis/run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/metrics.hpp"

namespace sdre {

RunMetrics compute_run_metrics(const Trajectory& trajectory, double settling_band) {
  RunMetrics metrics;
  const auto& samples = trajectory.samples;
  if (samples.empty()) return metrics;
  const int n = trajectory.joints;
  std::vector<double> t(samples.size());
  Eigen::MatrixXd error(static_cast<Eigen::Index>(samples.size()), n);
  metrics.min_elongation_m = samples[0].elongation.minCoeff();
  metrics.max_elongation_m = samples[0].elongation.maxCoeff();
  // One pass over the samples, one view each, in plain loops over the joints and the tendons
  // (elongation and tension have an entry per tendon). This runs once, cold, at the end of every
  // run: Eigen's reductions of run-time size cost more there than the few comparisons.
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const TrajectorySampleView s = samples[k];
    t[k] = s.t;
    for (int j = 0; j < n; ++j) error(static_cast<Eigen::Index>(k), j) = s.x[j];
    for (Eigen::Index i = 0; i < s.tension.size(); ++i) {
      metrics.peak_tension_N = std::max(metrics.peak_tension_N, s.tension[i]);
      metrics.min_elongation_m = std::min(metrics.min_elongation_m, s.elongation[i]);
      metrics.max_elongation_m = std::max(metrics.max_elongation_m, s.elongation[i]);
    }
    metrics.slack_samples += s.slack_tendons > 0;
    metrics.out_of_range_samples += s.out_of_range_tendons > 0;
  }
  const double settled = settling_time(t, error, settling_band);
  if (settled >= 0.0) metrics.settling_time_s = settled;
  metrics.iae = integral_absolute_error(t, error);
  metrics.itae = integral_time_absolute_error(t, error);
  for (int j = 0; j < n; ++j) {
    const double e0 = error(0, j);
    if (e0 == 0.0) continue;
    const double past = (-std::copysign(1.0, e0) * error.col(j)).maxCoeff();
    metrics.overshoot_deg = std::max(metrics.overshoot_deg, past * 180.0 / std::numbers::pi);
  }
  return metrics;
}

SolverStatistics compute_solver_statistics(const Trajectory& trajectory) {
  SolverStatistics stats;
  std::vector<double> times;
  for (const TrajectorySampleView& s : trajectory.samples) {
    if (s.fallback) {
      ++stats.fallbacks;
    } else if (std::isfinite(s.residual)) {
      stats.max_residual = std::max(stats.max_residual, s.residual);
    }
    if (s.solve_us > 0.0) times.push_back(s.solve_us);
  }
  stats.solves = static_cast<long>(times.size());
  if (times.empty()) return stats;
  std::sort(times.begin(), times.end());
  auto quantile = [&](double p) {
    const double position = p * static_cast<double>(times.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(position));
    const std::size_t hi = std::min(lo + 1, times.size() - 1);
    return times[lo] + (position - static_cast<double>(lo)) * (times[hi] - times[lo]);
  };
  stats.median_us = quantile(0.5);
  stats.p99_us = quantile(0.99);
  return stats;
}

}  // namespace sdre
