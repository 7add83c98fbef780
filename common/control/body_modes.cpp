#include "control/body_modes.h"

#include <stdexcept>

namespace suspension::control {

BodyModes::BodyModes(std::vector<CornerPosition> corners)
    : corners_(std::move(corners)), scratch_(static_cast<Eigen::Index>(corners_.size())) {
  if (corners_.empty()) throw std::invalid_argument("BodyModes: no corners");
  set_usable(std::vector<bool>(corners_.size(), true));
}

bool BodyModes::set_usable(const std::vector<bool>& usable) {
  if (usable.size() != corners_.size()) throw std::invalid_argument("BodyModes::set_usable: wrong corner count");
  if (usable == usable_ && b_.rows() != 0) return determined();
  usable_ = usable;
  const auto n = static_cast<Eigen::Index>(corners_.size());
  b_ = Eigen::MatrixXd::Zero(n, 3);
  int used = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!usable_[static_cast<std::size_t>(i)]) continue;
    const auto& c = corners_[static_cast<std::size_t>(i)];
    b_.row(i) << 1.0, -c.x_m, c.y_m;
    ++used;
  }
  // Complete orthogonal decomposition: the pseudo-inverse also where fewer
  // than three corners (or collinear ones) leave a mode undetermined.
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(b_);
  rank_ = static_cast<int>(cod.rank());
  pinv_ = cod.pseudoInverse();      // 3 x N
  allocation_ = pinv_.transpose();  // B (B^T B)^+ = (B^+)^T
  // Left null space over the usable rows: the redundant combinations.
  const int redundant = used - rank_;
  null_basis_.resize(n, std::max(0, redundant));
  if (redundant > 0) {
    Eigen::MatrixXd projector = -b_ * pinv_;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (usable_[static_cast<std::size_t>(i)]) projector(i, i) += 1.0;
    }
    // The projector onto the redundant space is symmetric with eigenvalues
    // 0 and 1; its unit eigenvectors are the basis.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(projector);
    null_basis_ = eig.eigenvectors().rightCols(redundant);
  }
  coordinates_ = Eigen::VectorXd::Zero(null_basis_.cols());
  return determined();
}

Eigen::Vector3d BodyModes::modal(const double* corner_values) const {
  for (Eigen::Index i = 0; i < scratch_.size(); ++i) {
    scratch_[i] = usable_[static_cast<std::size_t>(i)] ? corner_values[i] : 0.0;
  }
  return pinv_ * scratch_;
}

void BodyModes::allocate(const Eigen::Vector3d& wrench, double* corner_forces_n) const {
  scratch_.noalias() = allocation_ * wrench;
  for (Eigen::Index i = 0; i < scratch_.size(); ++i) corner_forces_n[i] = scratch_[i];
}

void BodyModes::redundant(const double* corner_values, double* out) const {
  for (Eigen::Index k = 0; k < null_basis_.cols(); ++k) {
    double sum = 0;
    for (Eigen::Index i = 0; i < null_basis_.rows(); ++i) {
      if (usable_[static_cast<std::size_t>(i)]) sum += null_basis_(i, k) * corner_values[i];
    }
    out[k] = sum;
  }
}

void BodyModes::redundant_part(const double* corner_values, double* out) const {
  for (Eigen::Index i = 0; i < scratch_.size(); ++i) {
    scratch_[i] = usable_[static_cast<std::size_t>(i)] ? corner_values[i] : 0.0;
  }
  coordinates_.noalias() = null_basis_.transpose() * scratch_;
  for (Eigen::Index i = 0; i < scratch_.size(); ++i) out[i] = null_basis_.row(i).dot(coordinates_);
}

}  // namespace suspension::control
