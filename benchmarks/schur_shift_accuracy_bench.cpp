// Accuracy study for the Schur backend's shift hints (RiccatiSettings::shift_hints_min_n): forward
// errors of X on random CAREs with and without them, against a reference from Newton's method in
// long double (a different algorithm and precision: Kronecker-form Lyapunov solves, six steps from
// the double solution). Prints one line per size and scaling, median / 90th percentile / max and
// the mean of log10(error). `make bench` runs it; a few seconds.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "solvers/riccati_solver.hpp"

namespace {

using Eigen::MatrixXd;
using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LongVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

LongMatrix newton_reference(const LongMatrix& a, const LongMatrix& g, const LongMatrix& q,
                            LongMatrix x) {
  const Eigen::Index n = a.rows();
  for (int step = 0; step < 6; ++step) {
    const LongMatrix r = a.transpose() * x + x * a - x * g * x + q;
    const LongMatrix ac = a - g * x;
    LongMatrix k = LongMatrix::Zero(n * n, n * n);  // vec(Ac^T N + N Ac)
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index l = 0; l < n; ++l) {
          k(i + j * n, l + j * n) += ac(l, i);
          k(i + j * n, i + l * n) += ac(l, j);
        }
    const LongVector step_vec =
        k.partialPivLu().solve(-Eigen::Map<const LongVector>(r.data(), n * n));
    const LongMatrix step_matrix = Eigen::Map<const LongMatrix>(step_vec.data(), n, n);
    x += 0.5L * (step_matrix + step_matrix.transpose());
  }
  return x;
}

struct Summary {
  double median, p90, max, mean_log10;
  int failed;
};

// Random A, B (n x n/2), Q = C^T C, R = I; with spread > 0 the states are scaled by 10^(spread z).
Summary study(int n, double spread, int trials, bool hints) {
  std::mt19937 rng(42 + n);
  std::normal_distribution<double> normal;
  auto random = [&](Eigen::Index r, Eigen::Index c) {
    MatrixXd m(r, c);
    for (Eigen::Index j = 0; j < c; ++j)
      for (Eigen::Index i = 0; i < r; ++i) m(i, j) = normal(rng);
    return m;
  };
  sdre::RiccatiSettings settings;
  settings.shift_hints_min_n = hints ? 1 : 0;
  auto solver = sdre::make_riccati_solver("schur", settings);
  std::vector<double> errors;
  int failed = 0;
  for (int t = 0; t < trials; ++t) {
    MatrixXd d = MatrixXd::Identity(n, n);
    for (int i = 0; i < n; ++i) d(i, i) = std::pow(10.0, spread * normal(rng));
    const MatrixXd a = d * random(n, n) * d.inverse();
    const int m = std::max(1, n / 2);
    const MatrixXd b = d * random(n, m);
    const MatrixXd c = random(n, n) * d.inverse();
    const MatrixXd q = c.transpose() * c, r = MatrixXd::Identity(m, m);
    const sdre::RiccatiResult result = solver->solve({a, b, q, r});
    if (!result.ok()) {
      ++failed;
      continue;
    }
    const LongMatrix bl = b.cast<long double>();
    const LongMatrix reference =
        newton_reference(a.cast<long double>(), bl * bl.transpose(), q.cast<long double>(),
                         result.X.cast<long double>());
    errors.push_back(
        static_cast<double>((result.X.cast<long double>() - reference).norm() / reference.norm()));
  }
  std::sort(errors.begin(), errors.end());
  double log_sum = 0.0;
  for (double e : errors) log_sum += std::log10(std::max(e, 1e-18));
  const auto at = [&](double f) {
    return errors[static_cast<std::size_t>(f * (errors.size() - 1))];
  };
  return {at(0.5), at(0.9), errors.back(), log_sum / double(errors.size()), failed};
}

}  // namespace

int main() {
  constexpr int kTrials = 300;
  std::printf(
      "Schur backend, forward error of X against a long-double Newton reference, %d random "
      "CAREs per row\n",
      kTrials);
  std::printf("%3s %6s | %-40s | %-40s\n", "n", "spread",
              "without hints: median p90 max mean-log10", "with hints: median p90 max mean-log10");
  for (double spread : {0.0, 1.0}) {
    for (int n : {2, 3, 4, 6, 8}) {
      const Summary off = study(n, spread, kTrials, false), on = study(n, spread, kTrials, true);
      std::printf("%3d %6.1f | %8.2e %8.2e %8.2e %7.3f %s | %8.2e %8.2e %8.2e %7.3f %s\n", n,
                  spread, off.median, off.p90, off.max, off.mean_log10,
                  off.failed ? "(failures)" : "", on.median, on.p90, on.max, on.mean_log10,
                  on.failed ? "(failures)" : "");
    }
  }
}
