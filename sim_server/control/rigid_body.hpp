#pragma once
// Exact rigid-body equations in the controller's state, for the NLDI model
// x' = f(x) + g(x) u (fdm.md, "Non-linear dynamic inversion").
//
// State x = (u v w p q r phi theta psi): body-axis velocity relative to the
// air mass (m/s, FRD), body rates (rad/s), Euler angles 3-2-1 (rad).
// Newton-Euler in body axes with the full inertia tensor (Ixz included):
//   [u v w]' = -w x [u v w] + R^T g + F_aero / m
//   I w'     = M_aero - w x (I w)
//   Euler-angle kinematics:
//   phi'   = p + (q sin phi + r cos phi) tan theta
//   theta' = q cos phi - r sin phi
//   psi'   = (q sin phi + r cos phi) / cos theta
// (Padfield, Helicopter Flight Dynamics, 2nd ed., eqs. 3.1-3.3, 3.37.)

#include <Eigen/Dense>

namespace pilcfd::control {

using State = Eigen::Matrix<double, 9, 1>;
using Controls = Eigen::Matrix<double, 4, 1>;
// Aerodynamic accelerations: (X/m, Y/m, Z/m) in m/s^2 and I^-1 (L, M, N) in rad/s^2.
using AeroAccel = Eigen::Matrix<double, 6, 1>;

enum StateIndex { U = 0, V, W, P, Q, R, PHI, THETA, PSI };
enum ControlIndex { LAT = 0, LON, COL, PED };

struct MassProperties {
  double mass_kg = 0.0;
  double ixx_kgm2 = 0.0;
  double iyy_kgm2 = 0.0;
  double izz_kgm2 = 0.0;
  double ixz_kgm2 = 0.0;  // product of inertia, positive as in Padfield's convention
  Eigen::Matrix3d inertia() const;
};

// The rigid-body part of x' with no aerodynamic load (gravity, Coriolis,
// gyroscopic and kinematic terms).
State rigid_body_derivative(const State& x, const MassProperties& mp, double g_mps2);

// x' for a given aerodynamic acceleration.
State derivative_with_aero(const State& x, const AeroAccel& aero, const MassProperties& mp, double g_mps2);

// Vertical speed, positive up, m/s: V_z = u sin(theta) - v sin(phi) cos(theta) - w cos(phi) cos(theta).
double vertical_speed(const State& x);

// Euler-angle rates (phi', theta', psi') from the state.
Eigen::Vector3d euler_rates(const State& x);

}  // namespace pilcfd::control
