#pragma once
// The body as one rigid plate over N corners (docs/equations.md section 1): the
// vertical motion of corner i's body point is
//   zB_i = z - x_i theta + y_i phi        (pitch nose down, roll left up)
// so corner quantities u (accelerations, deflections, forces) relate to the
// modal ones q = [heave, pitch, roll] through u = B q with B_i = [1, -x_i, y_i],
// and corner forces f make the modal wrench [F, M_pitch, M_roll] = B^T f
// (the full car's equations of motion, common/dynamics/full_car.cpp).
//
// Used by the supervisor for any corner layout: the modal estimate (least
// squares over the corners it has), the rigid-body redundancy of the body
// accelerometers (the part of u outside the column space of B, N - 3
// combinations), and the allocation of a modal wrench to corner forces
// (minimum norm, within each corner's limit). Sized at construction; a
// change of the set of usable corners (an event, not a sample) recomputes
// the projections, nothing else allocates.

#include <Eigen/Dense>

#include <cstdint>
#include <vector>

namespace suspension::control {

struct CornerPosition {
  double x_m = 0;  // forward of the centre of gravity
  double y_m = 0;  // left of the centre line
};

class BodyModes {
 public:
  explicit BodyModes(std::vector<CornerPosition> corners);

  int corner_count() const { return static_cast<int>(corners_.size()); }

  // Which corners may be used (their signals are valid, their actuators
  // answer). Recomputes the projections when the set changes; returns
  // whether the three modes are still determined (rank 3).
  bool set_usable(const std::vector<bool>& usable);
  bool determined() const { return rank_ == 3; }
  const std::vector<bool>& usable() const { return usable_; }

  // q = argmin |B q - u| over the usable corners (unusable entries ignored).
  Eigen::Vector3d modal(const double* corner_values) const;
  // Corner forces of minimum norm producing the wrench over the usable
  // corners (zero at the others).
  void allocate(const Eigen::Vector3d& wrench, double* corner_forces_n) const;
  // The redundant part of corner values (rigid-body consistency): the
  // coordinates of u in an orthonormal basis of the left null space of B
  // over the usable corners; N_usable - 3 of them (none with 3 corners).
  int redundant_count() const { return static_cast<int>(null_basis_.cols()); }
  void redundant(const double* corner_values, double* out) const;
  // The same in corner coordinates, N (N^T u): per corner, what of its
  // value no rigid motion of the usable corners explains (its norm is the
  // norm of redundant(); zero at unusable corners).
  void redundant_part(const double* corner_values, double* out) const;
  // How much of a value at corner i is redundant, (N N^T)_ii in [0, 1]: an
  // error d there shows in redundant_part with norm d sqrt(share); 0 for a
  // corner no combination sees.
  double redundant_share(int corner) const { return null_basis_.row(corner).squaredNorm(); }

 private:
  std::vector<CornerPosition> corners_;
  std::vector<bool> usable_;
  Eigen::MatrixXd b_;           // N x 3, rows of unusable corners zero
  Eigen::MatrixXd pinv_;        // 3 x N: (B^T B)^+ B^T
  Eigen::MatrixXd allocation_;  // N x 3: B (B^T B)^+
  Eigen::MatrixXd null_basis_;  // N x (N_usable - 3)
  int rank_ = 0;
  mutable Eigen::VectorXd scratch_, coordinates_;
};

}  // namespace suspension::control
