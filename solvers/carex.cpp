#include "solvers/carex.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace sdre {
namespace {

Eigen::MatrixXd mat(int r, int c, std::initializer_list<double> v) {
  Eigen::MatrixXd m(r, c);
  auto it = v.begin();
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = *it++;
  return m;
}

}  // namespace

std::vector<CarexCase> carex_closed_form_cases() {
  std::vector<CarexCase> cases;
  cases.push_back({"1.1", mat(2, 2, {0, 1, 0, 0}), mat(2, 1, {0, 1}), mat(2, 2, {1, 0, 0, 2}),
                   mat(1, 1, {1}), mat(2, 2, {2, 1, 1, 2})});
  cases.push_back({"1.2", mat(2, 2, {4, 3, -4.5, -3.5}), mat(2, 1, {1, -1}),
                   mat(2, 2, {9, 6, 6, 4}), mat(1, 1, {1}),
                   (1 + std::sqrt(2.0)) * mat(2, 2, {9, 6, 6, 4})});
  {
    const double d = 1e-6, dd = d * d, s = std::sqrt(1 + dd), s2 = 2 + s;
    cases.push_back({"2.1 (eps=1e-6)", mat(2, 2, {1, 0, 0, -2}), mat(2, 1, {d, 0}),
                     Eigen::MatrixXd::Ones(2, 2), mat(1, 1, {1}),
                     mat(2, 2, {(1 + s) / dd, 1 / s2, 1 / s2, (1 - dd / (s2 * s2)) / 4})});
  }
  {
    const double d = 1e6, s = std::sqrt(1 + 2 * d);
    cases.push_back({"2.3 (eps=1e6)", mat(2, 2, {0, d, 0, 0}), mat(2, 1, {0, 1}),
                     Eigen::MatrixXd::Identity(2, 2), mat(1, 1, {1}), mat(2, 2, {s / d, 1, 1, s})});
  }
  {
    const double d = 1e-7, d1 = d + 1;
    const double x1 = (2 * d1 + std::sqrt(2 * d1 * d1 + 2) + std::sqrt(2.0) * d) / 2;
    const double x2 = x1 / (x1 - d1);
    cases.push_back({"2.4 (eps=1e-7)", mat(2, 2, {d1, 1, 1, d1}), Eigen::MatrixXd::Identity(2, 2),
                     d * d * Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(2, 2),
                     mat(2, 2, {x1, x2, x2, x1})});
  }
  {
    // A = eps C diag(1,2,3) C, G = I / eps, Q = C diag(1/eps, 1, eps) C, C = I - 2/3 ones
    // (orthogonal and symmetric): three scalar CAREs seen through C.
    const double d = 1e6, dd = d * d;
    const Eigen::MatrixXd C =
        Eigen::MatrixXd::Identity(3, 3) - (2.0 / 3.0) * Eigen::MatrixXd::Ones(3, 3);
    CarexCase c;
    c.name = "2.6 (eps=1e6)";
    c.A = d * (C * Eigen::Vector3d(1, 2, 3).asDiagonal() * C);
    c.B = Eigen::MatrixXd::Identity(3, 3);
    c.R = d * Eigen::MatrixXd::Identity(3, 3);
    c.Q = C * Eigen::Vector3d(1 / d, 1, d).asDiagonal() * C;
    c.Q = (0.5 * (c.Q + c.Q.transpose())).eval();
    const Eigen::Vector3d x(dd + std::sqrt(1 + dd * dd), 2 * dd + std::sqrt(d + 4 * dd * dd),
                            3 * dd + d * std::sqrt(1 + 9 * dd));
    c.X = C * x.asDiagonal() * C;
    cases.push_back(c);
  }
  {
    // Periodic second difference: circulant, so X = F diag(lambda + sqrt(lambda^2 + 1)) F^H,
    // lambda_k = -2 + 2 cos(2 pi k / n); evaluated in long double.
    const int n = 64;
    CarexCase c;
    c.name = "#16 (n=64)";
    c.A = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
      c.A(i, i) = -2;
      c.A(i, (i + 1) % n) = 1;
      c.A((i + 1) % n, i) = 1;
    }
    c.B = Eigen::MatrixXd::Identity(n, n);
    c.R = Eigen::MatrixXd::Identity(n, n);
    c.Q = Eigen::MatrixXd::Identity(n, n);
    c.X.resize(n, n);
    const long double pi = 3.141592653589793238462643383279502884L;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        long double sum = 0;
        for (int k = 0; k < n; ++k) {
          const long double cs = std::cos(2 * pi * k / n);
          const long double lambda = -2 + 2 * cs;
          sum += (lambda + std::sqrt(lambda * lambda + 1)) * std::cos(2 * pi * k * (i - j) / n);
        }
        c.X(i, j) = static_cast<double>(sum / n);
      }
    }
    cases.push_back(c);
  }
  return cases;
}

double care_condition_number(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                             const Eigen::MatrixXd& q, const Eigen::MatrixXd& x) {
  const int n = static_cast<int>(a.rows());
  const Eigen::MatrixXd ac = a - g * x;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  // vec(Ac^T Z + Z Ac) = (I (x) Ac^T + Ac^T (x) I) vec Z.
  Eigen::MatrixXd omega(n * n, n * n), theta(n * n, n * n), pi(n * n, n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      omega.block(i * n, j * n, n, n) = I(i, j) * ac.transpose() + ac(j, i) * I;
      // vec(Z^T X + X Z) for the A perturbation (Z^T via the commutation, written directly below)
      pi.block(i * n, j * n, n, n) = x(i, j) * x;  // vec(X Z X) = (X (x) X) vec Z
    }
  // vec(X Z) = (I (x) X) vec Z, vec(Z^T X) = (X^T (x) I) P vec Z with P the commutation matrix.
  for (int col = 0; col < n * n; ++col) {
    Eigen::MatrixXd z = Eigen::MatrixXd::Zero(n, n);
    z(col % n, col / n) = 1;
    const Eigen::MatrixXd t = z.transpose() * x + x * z;
    theta.col(col) = Eigen::Map<const Eigen::VectorXd>(t.data(), n * n);
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(omega);
  const Eigen::MatrixXd inv = lu.inverse();
  const double k_q = inv.operatorNorm() * q.norm();
  const double k_a = (inv * theta).operatorNorm() * a.norm();
  const double k_g = (inv * pi).operatorNorm() * g.norm();
  return (k_q + k_a + k_g) / x.norm();
}

}  // namespace sdre
