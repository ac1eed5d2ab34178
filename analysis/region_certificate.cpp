#include "analysis/region_certificate.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace sdre {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

Eigen::VectorXd RegionMap::state(std::size_t flat, int state_size) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(state_size);
  for (std::size_t a = axes.size(); a-- > 0;) {
    const std::size_t count = axis_values[a].size();
    x[axes[a].index] = axis_values[a][flat % count];
    flat /= count;
  }
  return x;
}

namespace {

// The grid's smallest violating V overestimates the level wherever the violations reach closer
// to the origin between grid points: on the paper's box a sliver at low speed (Δq2 = -7°,
// Δq2' = 10°/s, V = 0.0037) lies between grid rows 100°/s apart and gave a level 4.3 times too
// large. Rays from the origin to the boundary points of a finer grid of the box (K points an
// axis, the largest K with at most kMaxRays boundary points), each stepped out in kSteps and
// stopped at its first violation (or unsolved point), whose crossing is bisected; the level is the
// smallest V at a violating end. A ray also stops where V passes the smallest violating V found
// so far: farther crossings cannot lower the level unless V falls again along the ray.
void refine_roa_along_rays(CertificateEvaluator& evaluator, RegionMap& map, int n) {
  constexpr long kMaxRays = 1024;
  constexpr int kSteps = 96, kBisections = 30;
  const auto d = static_cast<int>(map.axes.size());
  auto boundary_count = [&](long k) {
    return static_cast<long>(std::pow(k, d) - std::pow(std::max(0L, k - 2), d));
  };
  long points = 2;
  while (points <= kMaxRays && boundary_count(points + 1) <= kMaxRays) ++points;
  std::vector<Eigen::VectorXd> ends;
  long total = 1;
  for (int a = 0; a < d; ++a) total *= points;
  for (long k = 0; k < total; ++k) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    bool on_boundary = false;
    long rest = k;
    for (int a = d; a-- > 0;) {
      const long i = rest % points;
      rest /= points;
      on_boundary = on_boundary || i == 0 || i + 1 == points;
      const RegionAxisSpec& axis = map.axes[static_cast<std::size_t>(a)];
      x[axis.index] = axis.lower + (axis.upper - axis.lower) * static_cast<double>(i) /
                                       static_cast<double>(points - 1);
    }
    if (on_boundary) ends.push_back(std::move(x));
  }
  double best = std::min(map.roa_violation_level, map.roa_boundary_level);
  auto violates = [&](const Eigen::VectorXd& x, double& v) {
    const CertificatePoint p = evaluator.at(x);
    v = p.ok() ? p.V : 0.0;            // no certificate at an unsolved point: it limits at once
    return !p.ok() || !p.decreases();  // a sign within rounding limits too
  };
  for (const Eigen::VectorXd& end : ends) {
    if (end.isZero(0.0)) continue;  // the origin on the box's boundary: no direction
    ++map.roa_rays;
    double inside = 0.0;  // the last fraction of the ray with xᵀΔXx < 0
    for (int step = 1; step <= kSteps; ++step) {
      const double s = static_cast<double>(step) / kSteps;
      double v = 0.0;
      if (!violates(s * end, v)) {
        if (step == kSteps) map.roa_boundary_level = std::min(map.roa_boundary_level, v);
        if (v > best) break;
        inside = s;
        continue;
      }
      double outside = s, v_out = v;
      for (int i = 0; i < kBisections; ++i) {
        const double mid = 0.5 * (inside + outside);
        double vm = 0.0;
        if (violates(mid * end, vm)) {
          outside = mid;
          v_out = vm;
        } else {
          inside = mid;
        }
      }
      map.roa_ray_level = std::min(map.roa_ray_level, v_out);
      best = std::min(best, v_out);
      break;
    }
  }
  map.roa_ray_steps = kSteps;
}

}  // namespace

RegionMap evaluate_region(CertificateEvaluator& evaluator,
                          const std::vector<RegionAxisSpec>& axes) {
  RegionMap map;
  map.axes = axes;
  std::size_t total = 1;
  for (const RegionAxisSpec& axis : axes) {
    std::vector<double> values(static_cast<std::size_t>(axis.points));
    for (int i = 0; i < axis.points; ++i) {
      values[static_cast<std::size_t>(i)] =
          axis.lower + (axis.upper - axis.lower) * i / (axis.points - 1);
    }
    map.axis_values.push_back(std::move(values));
    total *= static_cast<std::size_t>(axis.points);
  }
  const int n = evaluator.model().state_size();
  map.lambda_max.assign(total, kNaN);
  map.normalised_decrease.assign(total, kNaN);
  map.lyapunov.assign(total, kNaN);
  map.worst_lambda_max = -std::numeric_limits<double>::infinity();
  map.worst_decrease = -std::numeric_limits<double>::infinity();
  map.min_closed_loop_margin = std::numeric_limits<double>::infinity();
  map.roa_violation_level = std::numeric_limits<double>::infinity();
  map.roa_boundary_level = std::numeric_limits<double>::infinity();
  long certified = 0, decreasing = 0, origin_points = 0;
  for (std::size_t k = 0; k < total; ++k) {
    const Eigen::VectorXd x = map.state(k, n);
    // On the boundary of the box if any axis index is at an end.
    bool boundary = false;
    std::size_t rest = k;
    for (std::size_t a = axes.size(); a-- > 0;) {
      const std::size_t count = map.axis_values[a].size(), i = rest % count;
      boundary = boundary || i == 0 || i + 1 == count;
      rest /= count;
    }
    const CertificatePoint p = evaluator.at(x);
    const bool origin = x.isZero(0.0);
    origin_points += origin;
    if (!p.ok()) {
      ++map.unsolved;
      if (!origin) map.roa_violation_level = 0.0;  // no certificate at all there
      continue;
    }
    map.lambda_max[k] = p.lambda_max;
    map.lyapunov[k] = p.V;
    certified += p.delta_x_negative();
    if (p.lambda_max > map.worst_lambda_max) {
      map.worst_lambda_max = p.lambda_max;
      map.worst_lambda_state = x;
    }
    const Eigen::MatrixXd ac =
        evaluator.model().A(x) - evaluator.model().B(x) * p.K;  // A − B K = A − G X
    map.min_closed_loop_margin =
        std::min(map.min_closed_loop_margin, -ac.eigenvalues().real().maxCoeff());
    const Eigen::VectorXd ev =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p.X, Eigen::EigenvaluesOnly).eigenvalues();
    map.max_x_condition = std::max(map.max_x_condition, ev.maxCoeff() / ev.minCoeff());
    if (boundary) map.roa_boundary_level = std::min(map.roa_boundary_level, p.V);
    if (origin) continue;
    map.normalised_decrease[k] = p.xDx / p.V;
    decreasing += p.decreases();
    if (!p.decreases()) map.roa_violation_level = std::min(map.roa_violation_level, p.V);
    if (map.normalised_decrease[k] > map.worst_decrease) {
      map.worst_decrease = map.normalised_decrease[k];
      map.worst_decrease_state = x;
    }
  }
  // Both of all the points they can hold at (unsolved ones count against them): the decrease's
  // was of the solved points only, which read high where the SDRE failed (review).
  map.certified_fraction = static_cast<double>(certified) / static_cast<double>(total);
  const long off_origin = static_cast<long>(total) - origin_points;
  map.decrease_fraction =
      off_origin > 0 ? static_cast<double>(decreasing) / static_cast<double>(off_origin) : 0.0;
  map.roa_ray_level = std::numeric_limits<double>::infinity();
  const bool origin_inside = std::all_of(axes.begin(), axes.end(), [](const RegionAxisSpec& a) {
    return a.lower <= 0.0 && 0.0 <= a.upper;
  });
  if (!origin_inside) {
    map.roa_limited_by = "none: the box does not contain the origin";
    return map;
  }
  refine_roa_along_rays(evaluator, map, n);
  const double level =
      std::min({map.roa_violation_level, map.roa_ray_level, map.roa_boundary_level});
  if (level > 0.0 && std::isfinite(level)) map.roa_level = level;
  if (!map.roa_level)
    map.roa_limited_by = "none: a sampled point without an SDRE solution, or a violation at V = 0";
  else if (level == map.roa_boundary_level)
    map.roa_limited_by = "the boundary of the box";
  else if (level == map.roa_ray_level)
    map.roa_limited_by =
        "a ray's first point with xᵀΔXx ≥ 0 (or within rounding of 0), between grid points";
  else
    map.roa_limited_by = "a grid point with xᵀΔXx ≥ 0 (or within rounding of 0)";
  return map;
}

MapExactness map_exactness(const SdlrModel& model, const std::vector<int>& axis_indices,
                           const std::vector<std::string>& names) {
  const int n = model.state_size();
  const std::vector<bool> depends = model.state_dependence();
  std::set<int> needed;
  std::string dependence;
  // ΔX(x) = Ẋ(ẋ(x)) − Q − XBR⁻¹BᵀX depends on the states X depends on, and on the components ẋ_i
  // (i among them) of the closed loop; where row i of B vanishes and row i of A is the same
  // sparse row everywhere, ẋ_i depends only on the columns of that row.
  Eigen::VectorXd probe1 = Eigen::VectorXd::LinSpaced(n, 0.3, -0.2);
  Eigen::VectorXd probe2 = Eigen::VectorXd::LinSpaced(n, -0.7, 0.5);
  const Eigen::MatrixXd a0 = model.A(Eigen::VectorXd::Zero(n)), a1 = model.A(probe1),
                        a2 = model.A(probe2);
  const Eigen::MatrixXd b0 = model.B(Eigen::VectorXd::Zero(n)), b1 = model.B(probe1),
                        b2 = model.B(probe2);
  for (int i = 0; i < n; ++i) {
    if (!depends[static_cast<std::size_t>(i)]) continue;
    needed.insert(i);
    dependence += (dependence.empty() ? "" : ", ") + names[static_cast<std::size_t>(i)];
    const bool kinematic = b0.row(i).isZero(0.0) && b1.row(i).isZero(0.0) &&
                           b2.row(i).isZero(0.0) && a0.row(i) == a1.row(i) &&
                           a0.row(i) == a2.row(i);
    if (!kinematic) {
      for (int j = 0; j < n; ++j) needed.insert(j);
      continue;
    }
    for (int j = 0; j < n; ++j) {
      if (a0(i, j) != 0.0) needed.insert(j);
    }
  }
  std::set<int> named(axis_indices.begin(), axis_indices.end());
  std::string needed_names;
  bool exact = true;
  for (int j : needed) {
    needed_names += (needed_names.empty() ? "" : ", ") + names[static_cast<std::size_t>(j)];
    exact = exact && named.count(j) > 0;
  }
  MapExactness out;
  out.exact = exact;
  if (dependence.empty()) {
    out.exact = true;
    out.reason = "A and B do not depend on the state: X and ΔX are constant, the map is exact";
  } else if (exact) {
    out.reason = "X depends on " + dependence + " only and ΔX on (" + needed_names +
                 ") only, all axes of the box: the λ_max(ΔX) map is exact, not a slice";
  } else {
    out.reason =
        "ΔX depends on (" + needed_names +
        "), not all of them axes of the box: the map is a slice with the other states at zero";
  }
  return out;
}

}  // namespace sdre
