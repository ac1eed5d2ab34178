#pragma once
// The record of one closed-loop run, one row per sample time t_k = k·T (the state measured at
// t_k, the input computed there and held until t_{k+1}), and how it is written to disk.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace sdre {

struct TrajectorySample {
  double t = 0.0;
  Eigen::VectorXd x;           // [Δq; Δq'] [rad, rad/s]
  Eigen::VectorXd u;           // Δθ [rad]
  Eigen::VectorXd elongation;  // l [m]
  Eigen::VectorXd tension;     // f_t(l) [N]
  double lyapunov = 0.0;       // V = xᵀ X(x) x
  double solve_us = 0.0;       // Riccati solve time at this sample [µs] (0 for a fixed gain)
  double residual = 0.0;       // normalised CARE residual of the X used
  int iterations = 0;
  bool fallback = false;  // the gain came from the failure policy, not from this sample's solve
  int slack_tendons = 0;  // tendons with l ≤ 0 (or clipped to zero tension)
  int out_of_range_tendons = 0;
  // With the certificate on (NaN where it cannot be formed, e.g. at a fallback gain):
  double vdot = 0.0;  // V̇ = xᵀẊx + 2xᵀXẋ with ẋ from the plant: what really happens
  double xdx = 0.0;   // xᵀΔX(x)x: the model's V̇ (Theorem 2.1)
  double lambda_max = 0.0;  // λ_max(ΔX(x)): < 0 is the theorem's condition (eq. 5)
};

struct Trajectory {
  int joints = 0;
  int tendons = 0;
  bool has_certificate = false;  // the Vdot, xDx, lambda_max columns are filled
  std::vector<TrajectorySample> samples;
  // Columns t, dq_1..dq_N, dqdot_1..dqdot_N, u_1..u_M, l_1..l_M, tension_1..tension_M, V,
  // solve_us, fallback, residual, iterations (and Vdot, xDx, lambda_max with the certificate);
  // doubles with 17 significant digits (round trip).
  std::string csv() const;
  // Writes csv() to `path` as write_file_atomically() does, formatted and written in blocks of
  // 64 KiB rather than built whole: a 1 s run's CSV is 0.5 MB, and a buffer that size costs its
  // page faults and cache misses on top of the formatting (issue 4).
  void write_csv(const std::string& path) const;
};

// Writes `text` to `path` through a temporary file in the same directory, renamed to `path`, so a
// reader never sees half a file: it sees the previous file, no file (the previous one is removed
// just before the rename, which ext4 makes much cheaper), or the whole new one. Throws
// std::runtime_error naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace sdre
