#pragma once
// Component 9: rigid body. Newton-Euler in body axes (x fwd, y right,
// z down) about the CG with the full inertia tensor
//   J = [[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]],
//   m (dV/dt + omega x V) = F_aero + m g,  J domega/dt + omega x J omega = M,
// attitude as the body -> NED quaternion, dq/dt = 1/2 q (x) (0, omega), with
// a first-order pull back to unit norm; NED position dX/dt = C_nb V.
// Euler-angle rates (3-2-1) are outputs for the linearisation.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pilcfd::fdm {

class RigidBody {
 public:
  struct Params {
    double mass_kg = 0.0;
    Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Identity();
  };
  struct Inputs {
    Eigen::Vector3d velocity_body_mps = Eigen::Vector3d::Zero();
    Eigen::Quaterniond attitude_nb = Eigen::Quaterniond::Identity();
    Eigen::Vector3d omega_body_radps = Eigen::Vector3d::Zero();
    Eigen::Vector3d force_body_N = Eigen::Vector3d::Zero();   // all but gravity
    Eigen::Vector3d moment_body_Nm = Eigen::Vector3d::Zero(); // about the CG
    double gravity_mps2 = 9.80665;
  };
  struct Outputs {
    Eigen::Vector3d velocity_dot_body_mps2 = Eigen::Vector3d::Zero();
    Eigen::Vector3d omega_dot_body_radps2 = Eigen::Vector3d::Zero();
    Eigen::Vector4d quaternion_dot = Eigen::Vector4d::Zero();  // (w, x, y, z)
    Eigen::Vector3d position_dot_ned_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d euler_rates_radps = Eigen::Vector3d::Zero();  // roll, pitch, yaw
    Eigen::Vector3d gravity_body_mps2 = Eigen::Vector3d::Zero();
  };

  explicit RigidBody(const Params& p);
  Outputs evaluate(const Inputs& in) const;
  const Params& params() const { return m_p; }

 private:
  Params m_p;
  Eigen::Matrix3d m_inv_inertia;
};

}  // namespace pilcfd::fdm
