#pragma once
// Worst-case search over a box of states, for the region certificates (e.g. the largest
// x^T Delta X(x) x, or the smallest LMI margin, over lower <= x <= upper): a multistart local
// maximiser built on Ipopt (solvers/ipopt_nlp.hpp, serialised process-wide; limited-memory BFGS
// Hessian, bound_relax_factor 0 so f is never evaluated outside the box).
//
//     maximise f(x)  s.t.  lower <= x <= upper,  one Ipopt solve from each start.
//
// A local method: the best of the local maxima found is a lower bound of the true maximum, exact
// only if some start lies in the basin of the global one. Choose the starts accordingly
// (box_random_starts gives reproducible uniform ones, box corners and the centre are natural).
//
// The gradient is optional. Without it, central differences with h_i = fd_relative_step *
// max(1, |x_i|) are used (one-sided, inward, where a central step would leave the box): 2 d
// evaluations of f per gradient, an error of O(h^2 f''') + O(eps |f| / h), about 1e-10 relative
// for the default 1e-5 on a smooth f. An exception thrown by f or grad is caught inside Ipopt's
// callbacks, ends that start (its error records the message) and never escapes.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace sdre {

using BoxObjective = std::function<double(const Eigen::Ref<const Eigen::VectorXd>& x)>;
using BoxGradient = std::function<void(const Eigen::Ref<const Eigen::VectorXd>& x,
                                       Eigen::Ref<Eigen::VectorXd> gradient)>;

struct BoxSearchSettings {
  int max_iterations = 300;        // Ipopt "max_iter" per start
  double tolerance = 1e-9;         // Ipopt "tol" (scaled KKT error)
  double fd_relative_step = 1e-5;  // finite-difference step (see above) without a gradient
};

struct BoxStartResult {
  Eigen::VectorXd start;
  Eigen::VectorXd x;    // Ipopt's final point (NaN if it returned none)
  double value = 0.0;   // f(x) (NaN if not evaluated)
  bool solved = false;  // Ipopt converged from this start and no callback threw
  std::string status;   // Ipopt's status in words (with the callback's error if one threw)
  int iterations = 0;
  double kkt_error = 0.0;  // Ipopt's unscaled KKT error at x
  std::string error;       // what a throwing callback said; empty if none threw
};

struct BoxSearchResult {
  Eigen::VectorXd best_x;  // the best solved start's x (else the best finite x; else NaN)
  double best_value = 0.0;
  int best_start = -1;     // index into starts; -1 if no start gave a finite value
  bool solved = false;     // the best start converged
  std::string status;      // its status in words
  double kkt_error = 0.0;  // its KKT error
  std::vector<BoxStartResult> starts;
};

// Throws std::invalid_argument for sizes that disagree, lower > upper, non-finite bounds, a start
// outside the box, an empty starts list or an empty f.
BoxSearchResult maximize_over_box(const BoxObjective& f, const BoxGradient& gradient,
                                  const Eigen::Ref<const Eigen::VectorXd>& lower,
                                  const Eigen::Ref<const Eigen::VectorXd>& upper,
                                  const std::vector<Eigen::VectorXd>& starts,
                                  const BoxSearchSettings& settings = {});

// count starts uniformly distributed in the box, reproducible for a seed (std::mt19937_64).
std::vector<Eigen::VectorXd> box_random_starts(const Eigen::Ref<const Eigen::VectorXd>& lower,
                                               const Eigen::Ref<const Eigen::VectorXd>& upper,
                                               int count, unsigned long seed);

}  // namespace sdre
