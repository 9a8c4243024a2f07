#include "rigid_body.hpp"

#include <cmath>

namespace pilcfd::control {

Eigen::Matrix3d MassProperties::inertia() const {
  Eigen::Matrix3d i;
  // FRD body axes, xz-plane symmetry: the tensor has -Ixz off the diagonal.
  i << ixx_kgm2, 0.0, -ixz_kgm2, 0.0, iyy_kgm2, 0.0, -ixz_kgm2, 0.0, izz_kgm2;
  return i;
}

Eigen::Vector3d euler_rates(const State& x) {
  double sphi = std::sin(x[PHI]);
  double cphi = std::cos(x[PHI]);
  double ctheta = std::cos(x[THETA]);
  double ttheta = std::tan(x[THETA]);
  return {x[P] + (x[Q] * sphi + x[R] * cphi) * ttheta, x[Q] * cphi - x[R] * sphi,
          (x[Q] * sphi + x[R] * cphi) / ctheta};
}

State rigid_body_derivative(const State& x, const MassProperties& mp, double g_mps2) {
  return derivative_with_aero(x, AeroAccel::Zero(), mp, g_mps2);
}

State derivative_with_aero(const State& x, const AeroAccel& aero, const MassProperties& mp, double g_mps2) {
  Eigen::Vector3d vel(x[U], x[V], x[W]);
  Eigen::Vector3d omega(x[P], x[Q], x[R]);
  double sphi = std::sin(x[PHI]);
  double cphi = std::cos(x[PHI]);
  double stheta = std::sin(x[THETA]);
  double ctheta = std::cos(x[THETA]);
  Eigen::Vector3d gravity_body(-g_mps2 * stheta, g_mps2 * sphi * ctheta, g_mps2 * cphi * ctheta);
  Eigen::Matrix3d inertia = mp.inertia();
  State dx;
  dx.segment<3>(U) = -omega.cross(vel) + gravity_body + aero.head<3>();
  dx.segment<3>(P) = inertia.ldlt().solve(-omega.cross(inertia * omega)) + aero.tail<3>();
  dx.segment<3>(PHI) = euler_rates(x);
  return dx;
}

double vertical_speed(const State& x) {
  return x[U] * std::sin(x[THETA]) - x[V] * std::sin(x[PHI]) * std::cos(x[THETA]) -
         x[W] * std::cos(x[PHI]) * std::cos(x[THETA]);
}

}  // namespace pilcfd::control
