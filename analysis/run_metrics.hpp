#pragma once
// What a regulation run achieved, from its trajectory: the numbers of summary.json.
#include <optional>

#include "analysis/trajectory.hpp"

namespace sdre {

struct RunMetrics {
  // First sample time after which every joint error stays within the band (a fraction of the
  // largest initial joint error); empty if the run ends outside it, and (run_controller) if it
  // stopped before its end, failed or interrupted.
  std::optional<double> settling_time_s;
  double iae = 0.0;   // ∫ Σ_j |Δq_j| dt [rad s]
  double itae = 0.0;  // ∫ t Σ_j |Δq_j| dt [rad s²]
  // Largest excursion past the target, against the sign of the initial error, over the joints
  // that start away from it [deg] (a joint starting on target has no overshoot, only excursion).
  double overshoot_deg = 0.0;
  double peak_tension_N = 0.0;
  double min_elongation_m = 0.0;
  double max_elongation_m = 0.0;
  long slack_samples = 0;         // samples with at least one slack tendon
  long out_of_range_samples = 0;  // samples with at least one tendon outside the NST's fit
};

RunMetrics compute_run_metrics(const Trajectory& trajectory, double settling_band);

struct SolverStatistics {
  // Of the per-sample solve times, failed solves (fallbacks) included: a sample's cost in the
  // loop is its solve's, whether or not it found an X.
  double median_us = 0.0;
  double p99_us = 0.0;
  double max_residual = 0.0;  // largest normalised CARE residual of an X that was used
  long fallbacks = 0;
  long solves = 0;  // samples with a timed solve, failed ones too
};

SolverStatistics compute_solver_statistics(const Trajectory& trajectory);

}  // namespace sdre
