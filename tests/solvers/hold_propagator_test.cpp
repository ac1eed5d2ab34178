// The exact hold step (solvers/hold_propagator.hpp) against an independent reference: e^G of the
// augmented matrix G = [[M, c], [0, 0]] T by a Taylor series with scaling and squaring in long
// double (64-bit significand; on the paper's hold matrices it agrees with mpmath's 50-digit expm to
// 4e-18 of ||e^G||_1), on the paper's hold matrices, random ones and badly scaled ones.
#include "solvers/hold_propagator.hpp"

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <stdexcept>

#include "tests/support/paper_sdre.hpp"

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

// e^g: g / 2^s with ||g / 2^s||_1 ≤ 1/2, 30 Taylor terms (truncation below 2^-30 / 30!), s
// squarings.
MatrixL reference_exp(const MatrixL& g) {
  const long double norm = g.cwiseAbs().colwise().sum().maxCoeff();
  int s = 0;
  while (std::ldexp(norm, -s) > 0.5L) ++s;
  const MatrixL b = g * std::ldexp(1.0L, -s);
  const auto n = g.rows();
  MatrixL term = MatrixL::Identity(n, n);
  MatrixL sum = term;
  for (int k = 1; k <= 30; ++k) {
    term = (term * b) / static_cast<long double>(k);
    sum += term;
  }
  for (int i = 0; i < s; ++i) sum = (sum * sum).eval();
  return sum;
}

MatrixL augmented(const MatrixXd& m, const VectorXd& c, double t) {
  const auto n = m.rows();
  MatrixL g = MatrixL::Zero(n + 1, n + 1);
  g.topLeftCorner(n, n) = m.cast<long double>() * static_cast<long double>(t);
  g.topRightCorner(n, 1) = c.cast<long double>() * static_cast<long double>(t);
  return g;
}

// x(T) by `propagator` and its error against e^G, component by component, relative to the size
// of what makes up that component: |x(T) - x_ref|_i / (|e^{MT}| |x| + |∫e^{Ms}ds c|)_i. One
// propagator serves a whole series of unrelated matrices: its balancing starts from the last one's.
double componentwise_error(sdre::HoldPropagator& propagator, const MatrixL& reference,
                           const MatrixXd& m, const VectorXd& c, double t, const VectorXd& x0) {
  const auto n = m.rows();
  VectorXd x = x0;
  propagator.advance(m, c, t, x);
  const Eigen::Matrix<long double, Eigen::Dynamic, 1> xl = x0.cast<long double>();
  const Eigen::Matrix<long double, Eigen::Dynamic, 1> exact =
      reference.topLeftCorner(n, n) * xl + reference.topRightCorner(n, 1);
  const Eigen::Matrix<long double, Eigen::Dynamic, 1> size =
      reference.topLeftCorner(n, n).cwiseAbs() * xl.cwiseAbs() +
      reference.topRightCorner(n, 1).cwiseAbs();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    REQUIRE(size(i) > 0.0L);
    const long double gap = std::abs(static_cast<long double>(x(i)) - exact(i));
    worst = std::max(worst, static_cast<double>(gap / size(i)));
  }
  return worst;
}

constexpr double kEps = 2.220446049250313e-16;

}  // namespace

TEST_CASE("hold step: the paper's hold matrices, against the long-double reference",
          "[hold-propagator][paper]") {
  // M(u) = A + [F_1 u … F_n u] = A with F2 u added to column 2, c = E u (the printed eq. 37),
  // T = 1 ms; u over the range a 1 s run of the paper visits, and beyond.
  const sdre::test::PaperSdre paper = sdre::test::load_paper_sdre();
  std::mt19937 rng(2015);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  sdre::HoldPropagator propagator(4);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    VectorXd u(paper.E.cols());
    for (Eigen::Index i = 0; i < u.size(); ++i) u(i) = (trial < 100 ? 0.1 : 1.0) * unit(rng);
    MatrixXd m = paper.A;
    m.col(1) += paper.F2 * u;
    const VectorXd c = paper.E * u;
    VectorXd x0(4);
    x0 << 1.6 * unit(rng), 1.6 * unit(rng), 10.0 * unit(rng), 10.0 * unit(rng);
    const MatrixL reference = reference_exp(augmented(m, c, 1e-3));
    worst = std::max(worst, componentwise_error(propagator, reference, m, c, 1e-3, x0));
  }
  INFO("largest componentwise error: " << worst << " (" << worst / kEps << " eps)");
  CHECK(worst < 16 * kEps);
}

TEST_CASE("hold step: random and badly scaled matrices, every size path", "[hold-propagator]") {
  // M = D^-1 R D with R random and D = diag(2^k): e^{MT} = D^-1 e^{RT} D exactly, so the reference
  // is the long-double series on the well-scaled R T. Sizes 2, 3, 4, 6 take the fixed-size
  // kernels, 5 and 8 the dynamic one; T = 1 (||M T||_1 up to ~10) also Eigen's squarings.
  std::mt19937 rng(4);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> exponent(-20, 20);
  for (int n : {2, 3, 4, 5, 6, 8}) {
    for (double t : {1e-3, 0.1, 1.0}) {
      for (bool badly_scaled : {false, true}) {
        sdre::HoldPropagator propagator(n);
        double worst = 0.0;
        for (int trial = 0; trial < 20; ++trial) {
          MatrixXd r(n, n);
          VectorXd c(n), x0(n), d(n + 1);
          for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) r(i, j) = normal(rng);
            c(j) = normal(rng);
            x0(j) = normal(rng);
            d(j) = badly_scaled ? std::ldexp(1.0, exponent(rng)) : 1.0;
          }
          d(n) = 1.0;
          // The similarity of the augmented matrix: M = D^-1 R D, c = D^-1 c_R, x = D^-1 x_R.
          const MatrixXd m = d.head(n).cwiseInverse().asDiagonal() * r * d.head(n).asDiagonal();
          const VectorXd cm = d.head(n).cwiseInverse().asDiagonal() * c;
          const VectorXd xm = d.head(n).cwiseInverse().asDiagonal() * x0;
          MatrixL reference = reference_exp(augmented(r, c, t));
          const Eigen::Matrix<long double, Eigen::Dynamic, 1> dl = d.cast<long double>();
          reference = dl.cwiseInverse().asDiagonal() * reference * dl.asDiagonal();
          worst = std::max(worst, componentwise_error(propagator, reference, m, cm, t, xm));
        }
        INFO("n = " << n << ", T = " << t << (badly_scaled ? ", badly scaled" : "")
                    << ": largest componentwise error " << worst << " (" << worst / kEps
                    << " eps)");
        CHECK(worst < 1e3 * kEps);
      }
    }
  }
}

TEST_CASE("hold step: a matrix the scaling cannot shrink still takes the squarings",
          "[hold-propagator]") {
  // M = [[0, w], [-w, 0]], T = 1: ||M T||_1 = 40 and no diagonal similarity lowers it; e^{MT} is
  // the rotation by w rad.
  const double w = 40.0;
  MatrixXd m(2, 2);
  m << 0.0, w, -w, 0.0;
  const VectorXd c = VectorXd::Zero(2);
  VectorXd x(2);
  x << 1.0, 0.0;
  sdre::HoldPropagator propagator(2);
  propagator.advance(m, c, 1.0, x);
  CHECK(x(0) == Approx(std::cos(w)).margin(1e-13));
  CHECK(x(1) == Approx(-std::sin(w)).margin(1e-13));
}

TEST_CASE("hold step: sizes and the interval are checked", "[hold-propagator][errors]") {
  sdre::HoldPropagator propagator(2);
  VectorXd x = VectorXd::Zero(2);
  CHECK_THROWS_AS(propagator.advance(MatrixXd::Zero(3, 3), VectorXd::Zero(2), 1.0, x),
                  std::invalid_argument);
  CHECK_THROWS_AS(propagator.advance(MatrixXd::Zero(2, 2), VectorXd::Zero(2), 0.0, x),
                  std::invalid_argument);
  CHECK_THROWS_AS(sdre::HoldPropagator(0), std::invalid_argument);
}
