#pragma once
// What parts, each off its reference by no more than its tolerance and
// all of them together by no more than the root-sum-square of their
// tolerances, explain of a residual at once: the statistical stack-up of
// independent parts' tolerances (the worst case, every part at its edge
// in the one combination that fits, is less likely than one part out of
// its tolerance). From the normal equations over a memory
// (C = sum p p' w, s = sum p e w) it maximises the power explained
//   2 s' a - a' C a   over   sum_j (a_j / t_j)^2 <= 1,
// a trust-region problem: in the scaled parameters b = a ./ t, with
// M = T C T and g = T s, the solution is (M + mu I) b = g with mu = 0
// where that b is within |b| <= 1, else the mu > 0 that puts it on |b| = 1
// (M's eigenvectors turn it into one equation in mu, solved by bisection).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace suspension::estimation {

class StackedToleranceFit {
 public:
  // For `size` parameters (the workspaces are sized once, here).
  explicit StackedToleranceFit(Eigen::Index size = 0);

  // The power explained with every parameter within `tolerance` (> 0
  // each) in the stack-up sense; the parameters in solution(). A
  // parameter whose pattern never occurred (its row of `cross` empty)
  // stays at 0.
  double fit(const Eigen::MatrixXd& cross, const Eigen::VectorXd& s, const Eigen::VectorXd& tolerance);
  const Eigen::VectorXd& solution() const { return a_; }

 private:
  Eigen::MatrixXd scaled_;
  Eigen::VectorXd scaled_s_, rotated_, b_, a_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen_;
};

}  // namespace suspension::estimation
