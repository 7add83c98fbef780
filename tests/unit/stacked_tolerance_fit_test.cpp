// Parts within their tolerances together (the root-sum-square stack-up,
// estimation/stacked_tolerance_fit.h): the unconstrained least squares
// where it is within, the optimality conditions of the constrained problem
// where it is not, two patterns that are the same, and patterns that
// never occurred.

#include "estimation/stacked_tolerance_fit.h"

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <cmath>
#include <random>

namespace suspension::estimation {
namespace {

struct NormalEquations {
  Eigen::MatrixXd cross;
  Eigen::VectorXd s;
};

// `rows` samples of `n` patterns (the second correlated with the first, as
// neighbouring corners' springs are), the residual made by `truth` and
// noise.
NormalEquations random_equations(int n, int rows, std::mt19937& rng, const Eigen::VectorXd& truth) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd p(rows, n);
  for (int r = 0; r < rows; ++r) {
    for (int j = 0; j < n; ++j) p(r, j) = normal(rng);
    if (n > 1) p(r, 1) = 0.8 * p(r, 0) + 0.2 * p(r, 1);
  }
  Eigen::VectorXd e = p * truth;
  for (int r = 0; r < rows; ++r) e[r] += 0.1 * normal(rng);
  return {p.transpose() * p, p.transpose() * e};
}

double explained_by(const NormalEquations& q, const Eigen::VectorXd& a) {
  return 2.0 * q.s.dot(a) - a.dot(q.cross * a);
}

TEST(StackedToleranceFit, IsTheLeastSquaresSolutionWhenThatIsWithin) {
  std::mt19937 rng(1);
  Eigen::VectorXd truth(4);
  truth << 0.01, -0.02, 0.005, 0.03;
  const NormalEquations q = random_equations(4, 400, rng, truth);
  const Eigen::VectorXd tolerance = Eigen::VectorXd::Constant(4, 1.0);
  StackedToleranceFit fit(4);
  const double explained = fit.fit(q.cross, q.s, tolerance);
  const Eigen::VectorXd exact = q.cross.ldlt().solve(q.s);
  EXPECT_LT((fit.solution() - exact).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(explained, q.s.dot(exact), 1e-9 * q.s.dot(exact));
}

TEST(StackedToleranceFit, MeetsTheOptimalityConditionsOnTheBoundary) {
  // The problem is convex: a with sum (a/t)^2 = 1 is its maximum exactly
  // when s - C a = mu D a for some mu >= 0 (D = diag(1 / t^2)).
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 2 + trial % 5;
    Eigen::VectorXd truth(n), tolerance(n);
    for (int j = 0; j < n; ++j) {
      truth[j] = uniform(rng);
      tolerance[j] = 0.1 + 0.3 * std::abs(uniform(rng));
    }
    const NormalEquations q = random_equations(n, 50, rng, truth);
    StackedToleranceFit fit(n);
    const double explained = fit.fit(q.cross, q.s, tolerance);
    const Eigen::VectorXd& a = fit.solution();
    const Eigen::VectorXd d_a = a.cwiseQuotient(tolerance.cwiseAbs2());
    ASSERT_NEAR(a.cwiseQuotient(tolerance).norm(), 1.0, 1e-9) << "trial " << trial;  // truth is far outside
    const Eigen::VectorXd gradient = q.s - q.cross * a;
    const double mu = gradient.dot(d_a) / d_a.squaredNorm();
    EXPECT_GT(mu, 0.0) << "trial " << trial;
    EXPECT_LT((gradient - mu * d_a).norm(), 1e-7 * gradient.norm()) << "trial " << trial;
    EXPECT_NEAR(explained, explained_by(q, a), 1e-9 * std::abs(explained));
    // and no point of the boundary tried at random explains more
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int k = 0; k < 200; ++k) {
      Eigen::VectorXd b(n);
      for (int j = 0; j < n; ++j) b[j] = normal(rng);
      EXPECT_LE(explained_by(q, tolerance.cwiseProduct(b / b.norm())), explained + 1e-9 * std::abs(explained));
    }
  }
}

TEST(StackedToleranceFit, TwoPartsWithOnePatternShareOneStackedTolerance) {
  // A residual that is 1.0 of a pattern two parts make alike, each with a
  // tolerance of 0.5: together they reach 0.5 sqrt(2) of it, not 1.0 (the
  // worst case) nor 0.5 (one part alone).
  Eigen::MatrixXd cross(2, 2);
  cross << 4, 4, 4, 4;
  const Eigen::Vector2d s(4, 4), tolerance(0.5, 0.5);
  StackedToleranceFit fit(2);
  const double explained = fit.fit(cross, s, tolerance);
  const double reach = 0.5 * std::sqrt(2.0);
  EXPECT_NEAR(fit.solution().sum(), reach, 1e-9);
  EXPECT_NEAR(fit.solution()[0], fit.solution()[1], 1e-9);
  EXPECT_NEAR(explained, 4.0 * (1.0 - (1.0 - reach) * (1.0 - reach)), 1e-9);
}

TEST(StackedToleranceFit, APatternThatNeverOccurredStaysAtZero) {
  Eigen::MatrixXd cross = Eigen::MatrixXd::Zero(3, 3);
  cross(0, 0) = 2;
  const Eigen::Vector3d s(1, 0, 0), tolerance(1, 1, 1);
  StackedToleranceFit fit(3);
  EXPECT_NEAR(fit.fit(cross, s, tolerance), 0.5, 1e-12);
  EXPECT_EQ(fit.solution()[1], 0.0);
  EXPECT_EQ(fit.solution()[2], 0.0);
  // Nothing at all: nothing explained, nothing moved.
  EXPECT_EQ(fit.fit(Eigen::MatrixXd::Zero(3, 3), Eigen::Vector3d::Zero(), tolerance), 0.0);
  EXPECT_EQ(fit.solution(), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace suspension::estimation
