#pragma once
// Step-response metrics of a regulation run: how fast and how well the joints return to the
// operating point. Inputs are a sampled trajectory: times t[k] and joint errors e[k] (rad).
#include <Eigen/Core>
#include <vector>

namespace sdre {

// Settling time: the first sample time after which every joint error stays within
// band_fraction (default 2 %) of the largest initial joint error |e_j(0)|, max over joints.
// Returns -1 if the run
// does not settle inside the window (callers report that as "not settled").
double settling_time(const std::vector<double>& t,
                     const Eigen::Ref<const Eigen::MatrixXd>& joint_error,
                     double band_fraction = 0.02);

// Integral of the absolute error summed over joints, ∫ Σ_j |e_j| dt (trapezoidal) [rad s].
double integral_absolute_error(const std::vector<double>& t,
                               const Eigen::Ref<const Eigen::MatrixXd>& joint_error);
// Integral of time-weighted absolute error ∫ t Σ_j |e_j| dt [rad s²].
double integral_time_absolute_error(const std::vector<double>& t,
                                    const Eigen::Ref<const Eigen::MatrixXd>& joint_error);

}  // namespace sdre
