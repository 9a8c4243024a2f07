// Equations, their sources and sign conventions: see fdm/body/rigid_body.hpp (Newton-Euler, quaternion).
#include "fdm/body/rigid_body.hpp"

#include <cmath>

#include "fdm/core/frames.hpp"

namespace pilcfd::fdm {

RigidBody::RigidBody(const Params& p) : m_p(p), m_inv_inertia(p.inertia_kgm2.inverse()) {}

RigidBody::Outputs RigidBody::evaluate(const Inputs& in) const {
  Outputs out;
  const Eigen::Quaterniond q = in.attitude_nb;
  const double norm2 = q.squaredNorm();
  const Eigen::Matrix3d c_nb = q.normalized().toRotationMatrix();
  const Eigen::Vector3d& v = in.velocity_body_mps;
  const Eigen::Vector3d& w = in.omega_body_radps;
  out.gravity_body_mps2 = c_nb.transpose() * Eigen::Vector3d(0.0, 0.0, in.gravity_mps2);
  out.velocity_dot_body_mps2 = in.force_body_N / m_p.mass_kg + out.gravity_body_mps2 - w.cross(v);
  out.omega_dot_body_radps2 = m_inv_inertia * (in.moment_body_Nm - w.cross(m_p.inertia_kgm2 * w));
  // dq/dt = 1/2 q (x) (0, w) + k (1 - |q|^2) q
  const Eigen::Quaterniond wq(0.0, w.x(), w.y(), w.z());
  const Eigen::Quaterniond qd = q * wq;
  const double k = 1.0 * (1.0 - norm2);
  out.quaternion_dot = Eigen::Vector4d(0.5 * qd.w() + k * q.w(), 0.5 * qd.x() + k * q.x(),
                                       0.5 * qd.y() + k * q.y(), 0.5 * qd.z() + k * q.z());
  out.position_dot_ned_mps = c_nb * v;
  const Eigen::Vector3d eul = frames::euler_from_quat(q);
  const double sphi = std::sin(eul.x());
  const double cphi = std::cos(eul.x());
  const double ctheta = std::cos(eul.y());
  const double ttheta = std::tan(eul.y());
  out.euler_rates_radps = Eigen::Vector3d(w.x() + (w.y() * sphi + w.z() * cphi) * ttheta,
                                          w.y() * cphi - w.z() * sphi,
                                          (w.y() * sphi + w.z() * cphi) / ctheta);
  return out;
}

}  // namespace pilcfd::fdm
