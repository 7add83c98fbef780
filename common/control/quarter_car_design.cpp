#include "control/quarter_car_design.h"

#include "control/matrix_exponential.h"
#include "control/riccati.h"

#include <Eigen/Eigenvalues>

namespace suspension::control {

QuarterCarModel quarter_car_model(const QuarterCarDesignParams& p) {
  const double mb = p.body_mass_kg, mw = p.wheel_mass_kg, cb = p.spring_npm, cw = p.tyre_npm, db = p.damping_nspm;
  QuarterCarModel m;
  // D = -x1, Ddot = x4 - x2.
  m.a << 0, 1, 0, -1,                        //
      -cb / mb, -db / mb, 0, db / mb,        // (5.1)
      0, 0, 0, 1,                            //
      cb / mw, db / mw, -cw / mw, -db / mw;  // (5.2)
  m.b << 0, 1 / mb, 0, -1 / mw;
  m.g << 0, 0, -1, 0;
  m.c << m.a.row(1),  //
      0, 0, -cw, 0,   //
      -1, 0, 0, 0;
  m.d << 1 / mb, 0, 0;
  return m;
}

LqDesign design_lq(const QuarterCarDesignParams& params, const LqWeights& w, double dt_s) {
  const QuarterCarModel m = quarter_car_model(params);
  const auto sampled = discretize_zoh<4, 1>(m.a, m.b, dt_s);
  const Eigen::Vector3d wy(w.body_accel, w.tyre_load, w.deflection);
  const Eigen::Matrix3d qy = wy.asDiagonal();
  const DesignMatrix q = m.c.transpose() * qy * m.c * dt_s;
  const Eigen::Matrix<double, 1, 1> r = (m.d.transpose() * qy * m.d).array() * dt_s + w.force * dt_s;
  const DesignInput s = m.c.transpose() * qy * m.d * dt_s;
  const auto solution = solve_dare<4, 1>(sampled.a, sampled.b, q, r, s);
  LqDesign out;
  out.gain = solution.gain;
  out.iterations = solution.iterations;
  out.residual = solution.residual;
  const DesignMatrix closed = sampled.a - sampled.b * solution.gain;
  out.closed_loop_spectral_radius = Eigen::EigenSolver<DesignMatrix>(closed, false).eigenvalues().cwiseAbs().maxCoeff();
  out.ok = solution.converged && out.closed_loop_spectral_radius < 1.0 && out.gain.allFinite();
  return out;
}

}  // namespace suspension::control
