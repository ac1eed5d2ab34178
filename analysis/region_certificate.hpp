#pragma once
// The certificate over a box of states: ΔX(x) on a grid over chosen state components (the others
// held at zero), the worst points, the fraction of the box where Theorem 2.1's condition holds,
// and a sampled region-of-attraction estimate. Sampled, not verified: a grid (and a search, where
// one is run on top) that finds no violation supports the certificate on the box; it does not
// prove it.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "analysis/certificate.hpp"

namespace sdre {

struct RegionAxisSpec {
  int index = 0;                    // state component
  double lower = 0.0, upper = 0.0;  // SI
  int points = 2;
};

struct RegionMap {
  std::vector<RegionAxisSpec> axes;
  std::vector<std::vector<double>> axis_values;  // SI, per axis
  // Row-major over the axes (the last axis varies fastest); NaN where no SDRE solution.
  std::vector<double> lambda_max;           // λ_max(ΔX(x))
  std::vector<double> normalised_decrease;  // xᵀΔXx / xᵀXx [1/s]; NaN at x = 0
  std::vector<double> lyapunov;             // V = xᵀXx
  double worst_lambda_max = 0.0;
  Eigen::VectorXd worst_lambda_state;
  double worst_decrease = 0.0;  // the largest normalised decrease (> 0: V grows there)
  Eigen::VectorXd worst_decrease_state;
  // Of the grid's points (x ≠ 0 for the decrease), unsolved ones included, where the sign is
  // decided beyond rounding (CertificatePoint::delta_x_negative, decreases).
  double certified_fraction = 0.0;      // points with λ_max(ΔX) < 0
  double decrease_fraction = 0.0;       // points (x ≠ 0) with xᵀΔXx < 0
  long unsolved = 0;                    // points where the SDRE has no stabilising solution
  double min_closed_loop_margin = 0.0;  // min over the grid of −max Re λ(A − G X)
  double max_x_condition = 0.0;         // max over the grid of cond(X)
  // The region-of-attraction level c: no sampled point of {V < c} (x ≠ 0) has xᵀΔXx ≥ 0, and c
  // is at most the smallest V on the box's boundary, so that the sampled slice of the level set
  // stays inside the box. Sampled: the grid, and rays from the origin to the boundary's grid
  // points stepped out to their first violation (bisected), which find violations that reach
  // closer to the origin between grid points. Empty when the box does not contain the origin,
  // or a violation or an unsolved point sits at it.
  std::optional<double> roa_level;
  double roa_violation_level = 0.0;  // smallest V at a violating grid point (∞ if none)
  double roa_ray_level = 0.0;        // smallest V at a ray's first violation (∞ if none)
  double roa_boundary_level = 0.0;   // smallest V on the box boundary
  std::string roa_limited_by;        // in words: what set c, or why there is none
  int roa_rays = 0, roa_ray_steps = 0;
  std::size_t size() const { return lambda_max.size(); }
  Eigen::VectorXd state(std::size_t flat_index, int state_size) const;
};

RegionMap evaluate_region(CertificateEvaluator& evaluator, const std::vector<RegionAxisSpec>& axes);

// Whether a map of λ_max(ΔX) over these axes is exact (ΔX depends on no other state) or a slice.
struct MapExactness {
  bool exact = false;
  std::string reason;
};
MapExactness map_exactness(const SdlrModel& model, const std::vector<int>& axis_indices,
                           const std::vector<std::string>& state_names);

}  // namespace sdre
