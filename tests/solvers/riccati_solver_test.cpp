// Properties and references for the Riccati backends (solvers/riccati_solver.hpp): every backend
// on the paper's SDRE, closed-form problems (scalar CAREs rotated and scaled, including badly
// scaled ones), backend agreement over the paper's sweep, one test per status, and no
// allocation on the hot path.
#include "solvers/riccati_solver.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <unsupported/Eigen/KroneckerProduct>
#include <vector>

#include "core/controller.hpp"
#include "tests/support/allocation_counter.hpp"
#include "tests/support/paper_sdre.hpp"
#include "tests/support/test_arms.hpp"

namespace {

using Eigen::MatrixXd;
using sdre::RiccatiStatus;

using sdre::test::dq2_at;
using sdre::test::PaperSdre;
PaperSdre load_paper() { return sdre::test::load_paper_sdre(); }

void check_properties(const sdre::RiccatiResult& r, const MatrixXd& A, const MatrixXd& B,
                      const MatrixXd& R) {
  REQUIRE(r.status == RiccatiStatus::kSuccess);
  CHECK(r.residual <= 1e-13);
  CHECK((r.X - r.X.transpose()).norm() <= 1e-14 * r.X.norm());
  CHECK(Eigen::SelfAdjointEigenSolver<MatrixXd>(r.X).eigenvalues().minCoeff() >=
        -1e-12 * r.X.norm());
  const MatrixXd K = R.llt().solve(B.transpose() * r.X);
  CHECK((K - r.K).norm() <= 1e-12 * K.norm());
  const Eigen::VectorXcd eig = (A - B * r.K).eigenvalues();
  CHECK(eig.real().maxCoeff() < 0.0);
  REQUIRE(r.closed_loop_eigenvalues.size() == A.rows());
  CHECK(r.closed_loop_eigenvalues.real().maxCoeff() < 0.0);
}

// Scalar CARE 2 a x - (b^2 / r) x^2 + q = 0 has x = (a + sqrt(a^2 + b^2 q / r)) r / b^2.
// Diagonal problems of such scalars, seen through an orthogonal change of state V, are full
// problems whose solution is V^T diag(x) V: a closed form at any scaling.
struct ClosedForm {
  MatrixXd A, B, Q, R, X;
};

ClosedForm closed_form(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& q,
                       unsigned seed) {
  const int n = static_cast<int>(a.size());
  std::srand(seed);
  const MatrixXd V = Eigen::HouseholderQR<MatrixXd>(MatrixXd::Random(n, n)).householderQ();
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) {
    const double g = b(i) * b(i);
    // Written without cancellation for a < 0: x = q / (sqrt(a^2 + g q) - a).
    x(i) = a(i) >= 0 ? (a(i) + std::sqrt(a(i) * a(i) + g * q(i))) / g
                     : q(i) / (std::sqrt(a(i) * a(i) + g * q(i)) - a(i));
  }
  ClosedForm c;
  c.A = V.transpose() * a.asDiagonal() * V;
  c.B = V.transpose() * b.asDiagonal();
  c.Q = V.transpose() * q.asDiagonal() * V;
  c.Q = 0.5 * (c.Q + c.Q.transpose()).eval();
  c.R = MatrixXd::Identity(n, n);
  c.X = V.transpose() * x.asDiagonal() * V;
  return c;
}

// The backends held to rounding-level accuracy and to no allocation on the hot path: all but
// ipopt-lmi, the slow independent route (tested to its own accuracy in ipopt_lmi_test.cpp).
std::vector<std::string> direct_backends() {
  std::vector<std::string> names;
  for (const std::string& name : sdre::riccati_solver_names())
    if (name != "ipopt-lmi") names.push_back(name);
  return names;
}

}  // namespace

TEST_CASE("registry creates every backend by name and lists them on an unknown name") {
  const std::vector<std::string> names = sdre::riccati_solver_names();
  REQUIRE(names == std::vector<std::string>{"schur", "newton-kleinman", "ipopt-lmi"});
  for (const std::string& name : names) CHECK(sdre::make_riccati_solver(name)->name() == name);
  // What the static sdre hands over to sdre-full for (experiments/cli/program.hpp).
  CHECK(sdre::riccati_solver_uses_plugin("ipopt-lmi"));
  CHECK_FALSE(sdre::riccati_solver_uses_plugin("schur"));
  CHECK_FALSE(sdre::riccati_solver_uses_plugin("newton-kleinman"));
  CHECK_FALSE(sdre::riccati_solver_uses_plugin("lmi"));
  try {
    sdre::make_riccati_solver("lmi");
    FAIL("expected std::invalid_argument");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("'lmi'") != std::string::npos);
    CHECK(what.find("'schur', 'newton-kleinman', 'ipopt-lmi'") != std::string::npos);
  }
}

TEST_CASE("every backend solves the paper's SDRE with a stabilising, symmetric PSD X") {
  const PaperSdre p = load_paper();
  for (const std::string& name : direct_backends()) {
    INFO(name);
    auto solver = sdre::make_riccati_solver(name);
    for (int k : {0, 700, 1333, 1999}) {
      const MatrixXd B = p.B(dq2_at(k));
      check_properties(solver->solve({p.A, B, p.Q, p.R}), p.A, B, p.R);
    }
  }
}

TEST_CASE("closed-loop eigenvalues of warm solves (QR with the last ones as hints) are right") {
  // A warm-started solve computes the eigenvalues of A - G X with the previous sample's as QR
  // shifts: they must be those of Eigen's general eigensolver, whatever the hints did.
  const PaperSdre p = load_paper();
  auto newton = sdre::make_riccati_solver("newton-kleinman");
  sdre::RiccatiResult r;
  MatrixXd previous;
  int warm = 0;
  for (int k = 0; k < 2000; k += 7) {
    const MatrixXd B = p.B(dq2_at(k));
    newton->solve({p.A, B, p.Q, p.R}, k == 0 ? nullptr : &previous, r);
    REQUIRE(r.ok());
    warm += r.warm_started ? 1 : 0;
    previous = r.X;
    const MatrixXd closed_loop = p.A - B * p.R.inverse() * B.transpose() * r.X;
    const Eigen::VectorXcd reference =
        Eigen::EigenSolver<MatrixXd>(closed_loop, false).eigenvalues();
    REQUIRE(r.closed_loop_eigenvalues.size() == reference.size());
    // Both ways: every computed eigenvalue is a reference one and every reference one computed.
    auto nearest = [](std::complex<double> z, const Eigen::VectorXcd& set) {
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < set.size(); ++j) best = std::min(best, std::abs(z - set(j)));
      return best;
    };
    for (Eigen::Index i = 0; i < reference.size(); ++i) {
      INFO("sample " << k << ", eigenvalue " << r.closed_loop_eigenvalues(i) << ", reference "
                     << reference(i));
      CHECK(nearest(r.closed_loop_eigenvalues(i), reference) <= 1e-9 * closed_loop.norm());
      CHECK(nearest(reference(i), r.closed_loop_eigenvalues) <= 1e-9 * closed_loop.norm());
    }
  }
  CHECK(warm >= 280);
}

TEST_CASE("backends agree to 1e-10 relative over the paper's dq2 sweep, Newton-Kleinman warm") {
  const PaperSdre p = load_paper();
  auto schur = sdre::make_riccati_solver("schur");
  // Defaults, and the SDRE loop's settings (no eigenvalues, no rcond), which take the same steps.
  for (const auto& settings : {sdre::RiccatiSettings{}, sdre::sdre_loop_riccati_settings()}) {
    auto newton = sdre::make_riccati_solver("newton-kleinman", settings);
    sdre::RiccatiResult rs, rn;
    MatrixXd previous;
    double worst = 0.0;
    int warm = 0;
    for (int k = 0; k < 2000; ++k) {
      const MatrixXd B = p.B(dq2_at(k));
      schur->solve({p.A, B, p.Q, p.R}, nullptr, rs);
      newton->solve({p.A, B, p.Q, p.R}, k == 0 ? nullptr : &previous, rn);
      REQUIRE(rs.ok());
      REQUIRE(rn.ok());
      warm += rn.warm_started ? 1 : 0;
      previous = rn.X;
      worst = std::max(worst, (rs.X - rn.X).norm() / rs.X.norm());
    }
    CHECK(warm == 1999);
    CHECK(worst <= 1e-10);
  }
}

TEST_CASE("with a full R, X solves the CARE and K = R^-1 B^T X for every state and input count") {
  // G = B R^-1 B^T and K go through R's Cholesky factor by substitutions, a few columns at a time
  // (solvers/riccati_solver.cpp). A diagonal R hides a wrong off-diagonal term, and the solver's
  // own residual uses its own G, so both are checked here against Eigen's dense solve: every count
  // of inputs with its own code (2, 3, 4, 6) and some without, every count of states from one
  // column up to a block of four and a remainder.
  std::mt19937 random(2015);
  std::normal_distribution<double> normal;
  const auto gaussian = [&](int rows, int cols) {
    MatrixXd m(rows, cols);
    for (int j = 0; j < cols; ++j)
      for (int i = 0; i < rows; ++i) m(i, j) = normal(random);
    return m;
  };
  for (int m : {1, 2, 3, 4, 5, 6, 7}) {
    for (int n : {1, 2, 3, 4, 5, 6, 7, 9}) {
      const MatrixXd A = gaussian(n, n), B = gaussian(n, m), C = gaussian(n, n);
      const MatrixXd Q = C.transpose() * C + MatrixXd::Identity(n, n);
      const MatrixXd F = gaussian(m, m);
      const MatrixXd R = F * F.transpose() + MatrixXd::Identity(m, m);
      const MatrixXd Rinv_BT = R.llt().solve(B.transpose());
      for (const std::string& name : direct_backends()) {
        INFO(name << ", n = " << n << ", m = " << m);
        const sdre::RiccatiResult r = sdre::make_riccati_solver(name)->solve({A, B, Q, R});
        REQUIRE(r.ok());
        const MatrixXd residual = A.transpose() * r.X + r.X * A - r.X * B * Rinv_BT * r.X + Q;
        const double scale =
            2.0 * A.norm() * r.X.norm() + (B * Rinv_BT).norm() * r.X.squaredNorm() + Q.norm();
        CHECK(residual.norm() <= 1e-12 * scale);
        const MatrixXd K = Rinv_BT * r.X;
        CHECK((K - r.K).norm() <= 1e-12 * K.norm());
      }
    }
  }
}

TEST_CASE("closed-form CAREs, also in badly scaled state coordinates, to a small forward error") {
  // A well-conditioned closed-form problem (scalar condition numbers below 10), then seen in
  // coordinates x' = D x with D = diag(1, s, 1/s, s^2): A' = D A D^-1, B' = D B, Q' = D^-1 Q D^-1,
  // X' = D^-1 X D^-1. The scaling changes nothing in exact arithmetic; a solver that balances
  // keeps the relative forward error at rounding level (measured entrywise relative to
  // sqrt(X'_ii X'_jj), the natural size of X'_ij).
  Eigen::VectorXd a(4), b(4), q(4);
  a << 1.0, -2.0, 0.5, -10.0;
  b << 1.0, 2.0, 0.5, 3.0;
  q << 1.0, 2.0, 1.0, 0.5;
  const ClosedForm c = closed_form(a, b, q, 7);
  for (double s : {1.0, 1e3, 1e6}) {
    Eigen::VectorXd d(4);
    d << 1.0, s, 1.0 / s, s * s;
    const MatrixXd D = d.asDiagonal(), Dinv = d.cwiseInverse().asDiagonal();
    const MatrixXd A = D * c.A * Dinv, B = D * c.B, Q = Dinv * c.Q * Dinv, X = Dinv * c.X * Dinv;
    for (const std::string& name : direct_backends()) {
      const sdre::RiccatiResult r = sdre::make_riccati_solver(name)->solve({A, B, Q, c.R});
      INFO(name << " scale " << s << ": " << sdre::to_string(r.status) << " " << r.detail);
      REQUIRE(r.ok());
      double worst = 0.0;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          worst = std::max(worst, std::abs(r.X(i, j) - X(i, j)) / std::sqrt(X(i, i) * X(j, j)));
      CHECK(worst <= 1e-13);
    }
  }
}

TEST_CASE("each status is reported for a problem that provokes it, with NaN X") {
  auto schur = sdre::make_riccati_solver("schur");
  const MatrixXd I2 = MatrixXd::Identity(2, 2);
  MatrixXd A(2, 2), B(2, 1), R(1, 1);
  A << 0, 1, -2, -3;
  B << 0, 1;
  R << 1;
  auto status_of = [&](const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& r) {
    const sdre::RiccatiResult res = schur->solve({a, b, q, r});
    if (!res.ok()) CHECK(res.X.array().isNaN().all());
    return res.status;
  };
  CHECK(status_of(A, B, I2, R) == RiccatiStatus::kSuccess);
  MatrixXd bad = A;
  bad(0, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(status_of(bad, B, I2, R) == RiccatiStatus::kInputNotFinite);
  CHECK(status_of(A, MatrixXd::Ones(3, 1), I2, R) == RiccatiStatus::kShapesInconsistent);
  MatrixXd q_asym(2, 2), q_indef(2, 2);
  q_asym << 1, 1, 0, 1;
  q_indef << 1, 0, 0, -1;
  CHECK(status_of(A, B, q_asym, R) == RiccatiStatus::kQNotSymmetricPsd);
  CHECK(status_of(A, B, q_indef, R) == RiccatiStatus::kQNotSymmetricPsd);
  CHECK(status_of(A, B, I2, -R) == RiccatiStatus::kRNotSymmetricPd);
  CHECK(status_of(A, B, I2, MatrixXd::Zero(1, 1)) == RiccatiStatus::kRNotSymmetricPd);
  // An unstable mode that B does not reach.
  MatrixXd a_uncontrollable(2, 2), b_uncontrollable(2, 1);
  a_uncontrollable << 1, 0, 0, -1;
  b_uncontrollable << 0, 1;
  CHECK(status_of(a_uncontrollable, b_uncontrollable, I2, R) == RiccatiStatus::kNotStabilisable);
  // An undamped oscillator that Q does not see: Hamiltonian eigenvalues +-i (a Jordan pair).
  MatrixXd oscillator(2, 2);
  oscillator << 0, 1, -1, 0;
  CHECK(status_of(oscillator, B, MatrixXd::Zero(2, 2), R) ==
        RiccatiStatus::kHamiltonianImaginaryAxis);
  // Newton-Kleinman allowed one step from a poor (but stabilising) warm start.
  sdre::RiccatiSettings one_step;
  one_step.max_iterations = 1;
  auto newton = sdre::make_riccati_solver("newton-kleinman", one_step);
  const MatrixXd zero = MatrixXd::Zero(2, 2);
  const sdre::RiccatiResult r = newton->solve({A, B, I2, R}, zero);
  CHECK(r.status == RiccatiStatus::kNoConvergence);
  CHECK(r.X.array().isNaN().all());
  for (RiccatiStatus s :
       {RiccatiStatus::kSuccess, RiccatiStatus::kInputNotFinite, RiccatiStatus::kShapesInconsistent,
        RiccatiStatus::kQNotSymmetricPsd, RiccatiStatus::kRNotSymmetricPd,
        RiccatiStatus::kNotStabilisable, RiccatiStatus::kHamiltonianImaginaryAxis,
        RiccatiStatus::kSingularSolve, RiccatiStatus::kNoConvergence}) {
    CHECK(!sdre::to_string(s).empty());
  }
  CHECK(sdre::to_string(RiccatiStatus::kNotStabilisable) == "(A, B) is not stabilisable");
}

TEST_CASE("the Lyapunov proof of a Hurwitz closed loop passes the stabilising X only") {
  // Decoupled scalar CAREs 2 a x - x^2 + q = 0 (B = R = I): x = a +- sqrt(a^2 + q), the + root
  // stabilising (a - x < 0). At 2 and 4 states (fixed sizes) and at 5 (the workspace).
  sdre::HurwitzCertificateWorkspace workspace;
  for (int n : {2, 4, 5}) {
    INFO("n = " << n);
    Eigen::VectorXd a(n), q(n);
    for (int i = 0; i < n; ++i) {
      a(i) = 1.0 + i;
      q(i) = 1.0;
    }
    const MatrixXd A = a.asDiagonal(), G = MatrixXd::Identity(n, n);
    const Eigen::VectorXd plus = a + (a.array().square() + q.array()).sqrt().matrix();
    const Eigen::VectorXd minus = a - (a.array().square() + q.array()).sqrt().matrix();
    const double norm_a = A.cwiseAbs().colwise().sum().maxCoeff(), norm_g = 1.0;
    // Seen through a rotation, so that the matrices are full.
    const MatrixXd V = Eigen::HouseholderQR<MatrixXd>(MatrixXd::Random(n, n)).householderQ();
    const auto rotated = [&](const MatrixXd& m) { return (V.transpose() * m * V).eval(); };
    const MatrixXd stabilising = rotated(plus.asDiagonal());
    CHECK(sdre::lyapunov_proves_hurwitz(rotated(A), G, stabilising, norm_a, norm_g, workspace));
    // Another solution of the same CARE, one mode on the anti-stabilising root (X indefinite).
    Eigen::VectorXd other = plus;
    other(n - 1) = minus(n - 1);
    CHECK_FALSE(sdre::lyapunov_proves_hurwitz(rotated(A), G, rotated(other.asDiagonal()), norm_a,
                                              norm_g, workspace));
    // Q singular on the last mode: X = 0 there is PSD and solves the CARE, its mode unstable.
    Eigen::VectorXd semi = plus;
    semi(n - 1) = 0.0;
    CHECK_FALSE(sdre::lyapunov_proves_hurwitz(rotated(A), G, rotated(semi.asDiagonal()), norm_a,
                                              norm_g, workspace));
    const MatrixXd ra = rotated(A);
    const sdre::test::AllocationCounter counter;  // the workspace is sized: nothing more
    CHECK(sdre::lyapunov_proves_hurwitz(ra, G, stabilising, norm_a, norm_g, workspace));
    CHECK(counter.count() == 0);
  }
}

TEST_CASE("an X whose closed loop is not Hurwitz is never reported as solved (review)") {
  // A badly scaled random problem (n = 8, m = 1, entries of A up to 2.6e6): U11 of the Schur
  // backend is singular to within 2.4e-16 and its X leaves A - G X unstable, while the residual
  // of norm bounds was 5e-27 and the Hamiltonian's stable eigenvalues, which were taken for the
  // closed loop's, are stable by construction. Against its terms' own sizes the residual now
  // refuses it first (0.083); the Lyapunov proof has its own test above. This one holds the
  // property whichever check refuses.
  std::ifstream in(
      sdre::test::source_path("tests/solvers/data/schur-unstable-closed-loop-n8.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto matrix = [&](const char* key) {
    const auto& rows = j.at(key);
    MatrixXd m(rows.size(), rows.at(0).size());
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index k = 0; k < m.cols(); ++k) m(i, k) = rows.at(i).at(k).get<double>();
    return m;
  };
  const MatrixXd A = matrix("A"), B = matrix("B"), Q = matrix("Q"), R = matrix("R");
  for (const std::string& name : direct_backends()) {
    for (const auto& settings : {sdre::RiccatiSettings{}, sdre::sdre_loop_riccati_settings()}) {
      INFO(name << ", closed-loop eigenvalues computed: "
                << settings.compute_closed_loop_eigenvalues);
      const sdre::RiccatiResult r = sdre::make_riccati_solver(name, settings)->solve({A, B, Q, R});
      INFO(r.detail);
      if (r.ok()) {
        CHECK((A - B * r.K).eigenvalues().real().maxCoeff() < 0.0);
      } else {
        CHECK(r.X.array().isNaN().all());
      }
    }
  }
}

TEST_CASE("input checks: an indefinite Q with a zero diagonal, a badly scaled R, G overflowing") {
  const MatrixXd I2 = MatrixXd::Identity(2, 2);
  // R badly scaled but regular (its rcond 1e-15 read as singular), and a G that overflows.
  MatrixXd r_spread(2, 2), b_huge(1, 1), one(1, 1);
  r_spread << 1e15, 0, 0, 1;
  b_huge << 1e200;
  one << 1;
  for (const std::string& name : direct_backends()) {
    INFO(name);
    const MatrixXd a2 = (MatrixXd(2, 2) << 1, 0, 0, 2).finished();
    const sdre::RiccatiResult spread =
        sdre::make_riccati_solver(name)->solve({a2, MatrixXd::Identity(2, 2), I2, r_spread});
    INFO(spread.detail);
    CHECK(spread.ok());
    const sdre::RiccatiResult huge =
        sdre::make_riccati_solver(name)->solve({one, b_huge, one, one});
    CHECK(huge.status == RiccatiStatus::kInputNotFinite);
    CHECK_THAT(huge.detail, Catch::Contains("overflows"));
  }
  // The symmetric indefinite Q with a zero diagonal that LDL^T's pivots took for PSD.
  MatrixXd a(2, 2), q(2, 2);
  a << 1, 0, 0, 2;
  q << 0, 1, 1, 0;
  for (const std::string& name : direct_backends()) {
    INFO(name);
    const sdre::RiccatiResult r = sdre::make_riccati_solver(name)->solve({a, I2, q, I2});
    CHECK(r.status == RiccatiStatus::kQNotSymmetricPsd);
    CHECK_THAT(r.detail, Catch::Contains("negative eigenvalue -1"));
  }
}

TEST_CASE("a barely controllable mode: the residual sees the error, and refinement removes it") {
  // A = diag(1, 2), B = (1, 1e-9): X22 is about 4e18. The residual normalised by the bound of
  // norms ||Q|| + 2 ||A|| ||X|| + ||G|| ||X||^2 (1.6e37 here, the terms themselves about 1e19)
  // read 9.4e-23 for a Schur X with a relative error of 1.1e-3, so no refinement step was taken
  // (review). The reference: Newton's iteration in long double from the result, the Lyapunov
  // step solved through its Kronecker form.
  MatrixXd A(2, 2), B(2, 1);
  A << 1, 0, 0, 2;
  B << 1, 1e-9;
  const MatrixXd Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  using Long = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const auto reference = [&](const MatrixXd& start) {
    const Long a = A.cast<long double>(), g = (B * B.transpose()).cast<long double>();
    const Long q = Q.cast<long double>(), identity = Long::Identity(2, 2);
    Long x = start.cast<long double>();
    for (int step = 0; step < 8; ++step) {
      const Long ac = a - g * x;
      const Long residual = a.transpose() * x + x * a - x * g * x + q;
      const Long kron = Eigen::kroneckerProduct(identity, ac.transpose()).eval() +
                        Eigen::kroneckerProduct(ac.transpose(), identity).eval();
      const Eigen::Matrix<long double, Eigen::Dynamic, 1> n = kron.fullPivLu().solve(
          -Eigen::Map<const Eigen::Matrix<long double, Eigen::Dynamic, 1>>(residual.data(), 4));
      x += Eigen::Map<const Long>(n.data(), 2, 2);
    }
    return x.cast<double>().eval();
  };
  for (const std::string& name : direct_backends()) {
    INFO(name);
    const sdre::RiccatiResult r = sdre::make_riccati_solver(name)->solve({A, B, Q, R});
    INFO(r.detail);
    REQUIRE(r.ok());
    const MatrixXd x = reference(r.X);
    CHECK((r.X - x).norm() <= 1e-12 * x.norm());
  }
}

TEST_CASE("A given as a block of a larger matrix (an outer stride) solves as a copy would") {
  // RiccatiProblem holds Eigen::Ref, which takes a block with its outer stride: Newton's closed
  // loop was formed as if A were contiguous (review).
  const PaperSdre p = load_paper();
  MatrixXd big = MatrixXd::Constant(7, 7, 1e3);
  big.topLeftCorner(4, 4) = p.A;
  const MatrixXd B = p.B(dq2_at(500));
  const sdre::RiccatiResult exact = sdre::make_riccati_solver("schur")->solve({p.A, B, p.Q, p.R});
  REQUIRE(exact.ok());
  const MatrixXd poor = 1.5 * exact.X;  // a stabilising start that needs Newton steps
  for (const std::string& name : direct_backends()) {
    INFO(name);
    for (const MatrixXd* warm : {static_cast<const MatrixXd*>(nullptr), &poor}) {
      INFO((warm != nullptr ? "warm" : "cold"));
      sdre::RiccatiResult rb, rc;
      sdre::make_riccati_solver(name)->solve({big.topLeftCorner(4, 4), B, p.Q, p.R}, warm, rb);
      sdre::make_riccati_solver(name)->solve({p.A, B, p.Q, p.R}, warm, rc);
      INFO(rb.detail);
      REQUIRE(rb.ok());
      REQUIRE(rc.ok());
      CHECK((rb.X - rc.X).norm() <= 1e-13 * rc.X.norm());
    }
  }
}

TEST_CASE("a non-stabilising warm start falls back to a cold start") {
  MatrixXd A(2, 2), B(2, 1), R(1, 1);
  A << 1, 1, 0, 2;  // unstable: X0 = 0 is not stabilising
  B << 0, 1;
  R << 1;
  auto newton = sdre::make_riccati_solver("newton-kleinman");
  const sdre::RiccatiResult r =
      newton->solve({A, B, MatrixXd::Identity(2, 2), R}, MatrixXd::Zero(2, 2));
  check_properties(r, A, B, R);
  CHECK_FALSE(r.warm_started);
}

TEST_CASE("Newton-Kleinman reusing an earlier sample's Lyapunov operator, also across jumps") {
  // Smooth stretches reuse the operator (chord steps only); the jumps make it stale (slow chords
  // or a failed Lyapunov inequality) and force a fresh factorisation. Either way the answer is
  // the one without reuse and the Schur solution's.
  const PaperSdre p = load_paper();
  auto schur = sdre::make_riccati_solver("schur");
  sdre::RiccatiSettings no_reuse;
  no_reuse.max_reused_chord_rate = 0.0;
  auto reusing = sdre::make_riccati_solver("newton-kleinman");
  auto fresh = sdre::make_riccati_solver("newton-kleinman", no_reuse);
  std::vector<int> samples(40);
  std::iota(samples.begin(), samples.end(), 0);
  for (int k : {400, 401, 402, 403, 1500, 1999, 1998, 1000, 1001, 1002, 1003, 1004})
    samples.push_back(k);
  sdre::RiccatiResult rs, rr, rf;
  MatrixXd previous_r, previous_f;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    INFO("sample " << samples[i]);
    const MatrixXd B = p.B(dq2_at(samples[i]));
    schur->solve({p.A, B, p.Q, p.R}, nullptr, rs);
    reusing->solve({p.A, B, p.Q, p.R}, i == 0 ? nullptr : &previous_r, rr);
    fresh->solve({p.A, B, p.Q, p.R}, i == 0 ? nullptr : &previous_f, rf);
    REQUIRE(rr.ok());
    REQUIRE(rf.ok());
    CHECK(rr.warm_started == (i != 0));
    CHECK((rr.X - rs.X).norm() <= 1e-10 * rs.X.norm());
    CHECK((rr.X - rf.X).norm() <= 1e-12 * rf.X.norm());
    CHECK(rr.residual <= 1e-13);
    previous_r = rr.X;
    previous_f = rf.X;
  }
}

TEST_CASE("chord steps on a reused operator that falter restart from the warm start (review)") {
  // Two warm solves in a row with the SDRE loop's settings. The second warm start is
  // stabilising (abscissa -1.75), and the first solve leaves its operator for reuse; the chord
  // steps on it falter, and Newton's steps from where they stopped converged to another CARE
  // solution, X indefinite and A - G X unstable (abscissa +2.56), reported as solved.
  MatrixXd B(2, 2), A1(2, 2), W1(2, 2), A2(2, 2), W2(2, 2);
  B << -0.23864729289795067, 0.7493828131151798, -0.12188761539134203, 1.1214648312258733;
  A1 << 0.1158445401068987, 0.0517962438463371, -2.3853492922502446, -0.9839487233444649;
  W1 << 4.050423050761276, -0.7557574912911467, -0.7557574912911467, 0.45783518352411134;
  A2 << -2.52698861157083, 0.19311531155097358, -2.1317096774555044, -1.3575327251928027;
  W2 << 4.054934027999837, -0.7580587754720427, -0.7580587754720427, 0.4588607422462566;
  const MatrixXd Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(2, 2);
  REQUIRE((A2 - B * B.transpose() * W2).eigenvalues().real().maxCoeff() < 0.0);
  for (const auto& settings : {sdre::RiccatiSettings{}, sdre::sdre_loop_riccati_settings()}) {
    INFO("closed-loop eigenvalues computed: " << settings.compute_closed_loop_eigenvalues);
    auto newton = sdre::make_riccati_solver("newton-kleinman", settings);
    sdre::RiccatiResult r;
    newton->solve({A1, B, Q, R}, &W1, r);
    REQUIRE(r.ok());
    newton->solve({A2, B, Q, R}, &W2, r);
    INFO(r.detail);
    REQUIRE(r.ok());
    const sdre::RiccatiResult reference = sdre::make_riccati_solver("schur")->solve({A2, B, Q, R});
    REQUIRE(reference.ok());
    CHECK((r.X - reference.X).norm() <= 1e-12 * reference.X.norm());
    CHECK((A2 - B * r.K).eigenvalues().real().maxCoeff() < 0.0);
  }
}

TEST_CASE("after the first call for a size, solve allocates nothing") {
  const PaperSdre p = load_paper();
  for (const std::string& name : direct_backends()) {
    INFO(name);
    auto solver = sdre::make_riccati_solver(name);
    sdre::RiccatiResult result;
    MatrixXd B = p.B(dq2_at(0));
    solver->solve({p.A, B, p.Q, p.R}, nullptr, result);
    MatrixXd previous = result.X;
    solver->solve({p.A, B, p.Q, p.R}, &previous, result);
    for (int k = 1; k < 50; ++k) {
      B = p.B(dq2_at(k));  // same size: no reallocation
      previous = result.X;
      long allocations = 0;
      {
        const sdre::test::AllocationCounter counter;
        solver->solve({p.A, B, p.Q, p.R}, &previous, result);
        solver->solve({p.A, B, p.Q, p.R}, nullptr, result);
        allocations = counter.count();
      }
      REQUIRE(result.ok());
      CHECK(allocations == 0);
    }
  }
}

TEST_CASE("Newton-Kleinman warm starts above the Kronecker size (Bartels-Stewart steps)") {
  // n = 5..8 > kronecker_max_n: the warm start's Hurwitz test is an eigenvalue computation and
  // every Newton step a Bartels-Stewart solve. The previous X of a slightly different problem.
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int n : {5, 8}) {
    INFO("n = " << n);
    MatrixXd A(n, n), B(n, 2);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) A(i, j) = normal(rng);
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < n; ++i) B(i, j) = normal(rng);
    const MatrixXd Q = MatrixXd::Identity(n, n), R = MatrixXd::Identity(2, 2);
    auto schur = sdre::make_riccati_solver("schur");
    auto newton = sdre::make_riccati_solver("newton-kleinman");
    const sdre::RiccatiResult start = schur->solve({A, B, Q, R});
    REQUIRE(start.ok());
    const MatrixXd B2 = 1.01 * B;
    const sdre::RiccatiResult reference = schur->solve({A, B2, Q, R});
    const sdre::RiccatiResult warm = newton->solve({A, B2, Q, R}, start.X);
    INFO(sdre::to_string(warm.status) << " " << warm.detail);
    REQUIRE(warm.ok());
    CHECK(warm.warm_started);
    CHECK(warm.iterations >= 1);
    CHECK((warm.X - reference.X).norm() <= 1e-10 * reference.X.norm());
  }
}
