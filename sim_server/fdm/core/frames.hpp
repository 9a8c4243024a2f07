#pragma once
// The frame chain of the flight model (spec README "Frames and units").
//
// Notation: C_ab is the direction-cosine matrix that takes the components of
// a vector in frame b to its components in frame a (v_a = C_ab v_b); its
// columns are b's axes written in a.
//
//   rotating (per blade, azimuth psi): x_r toward the blade trailing edge
//       (against the rotation), y_r radially outward along the undeflected
//       blade, z_r up along the rotor shaft (the thrust direction).
//   shaft (non-rotating, at the hub): x_s forward, y_s right, z_s down along
//       the shaft. psi is measured from the tail (blade over the tail boom,
//       y_r = -x_s) in the direction of rotation; the UH-60A rotor turns
//       counter-clockwise seen from above, so psi = 90 deg is the blade over
//       the right side (the advancing side).
//   body: x forward, y right, z down, origin at the CG. The shaft is tilted
//       forward by the angle i_s: the thrust axis -z_s is (sin i_s, 0, -cos i_s).
//   NED: earth axes north, east, down; C_nb from the attitude quaternion.
//   CFD: x = -North, y = East, z = Up (C_cfd_ned = diag(-1, 1, -1)).
//
// A blade point at distance rho from the coincident flap/lag hinge (hinge
// offset e from the shaft), flap beta (up positive) and lag delta (toward
// the trailing edge positive) sits in the rotating frame at
//   e y_r + rho (cos beta sin delta, cos beta cos delta, sin beta)
// (coupling.md, with rho = R r - e).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace pilcfd::fdm::frames {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// Rotating blade frame at azimuth psi -> shaft frame.
inline Mat3 rotating_to_shaft(double psi_rad) {
  const double s = std::sin(psi_rad);
  const double c = std::cos(psi_rad);
  Mat3 m;
  m << -s, -c, 0.0,  //
      -c, s, 0.0,    //
      0.0, 0.0, -1.0;
  return m;
}

// Shaft frame -> body frame for a shaft tilted forward by tilt_rad.
inline Mat3 shaft_to_body(double forward_tilt_rad) {
  const double s = std::sin(forward_tilt_rad);
  const double c = std::cos(forward_tilt_rad);
  Mat3 m;
  m << c, 0.0, -s,  //
      0.0, 1.0, 0.0, //
      s, 0.0, c;
  return m;
}

// Blade span axes (flapped by beta, lagged by delta) -> rotating frame:
// C_rb = R_z(-delta) R_x(beta); columns: chordwise toward the trailing edge,
// the span direction s, the blade normal.
inline Mat3 blade_to_rotating(double beta_rad, double delta_rad) {
  const double sb = std::sin(beta_rad);
  const double cb = std::cos(beta_rad);
  const double sd = std::sin(delta_rad);
  const double cd = std::cos(delta_rad);
  Mat3 m;
  m << cd, cb * sd, -sd * sb,  //
      -sd, cb * cd, -cd * sb,  //
      0.0, sb, cb;
  return m;
}

// Position of a blade point in the rotating frame (see the header comment).
inline Vec3 blade_point_rotating(double hinge_offset_m, double rho_m, double beta_rad,
                                 double delta_rad) {
  const double cb = std::cos(beta_rad);
  return Vec3(rho_m * cb * std::sin(delta_rad), hinge_offset_m + rho_m * cb * std::cos(delta_rad),
              rho_m * std::sin(beta_rad));
}

// A point given in the shaft frame (relative to the hub) -> body frame
// (relative to the CG).
inline Vec3 shaft_point_to_body(const Vec3& p_shaft, const Vec3& hub_body_m,
                                const Mat3& c_body_shaft) {
  return hub_body_m + c_body_shaft * p_shaft;
}

// Body-to-NED rotation from the attitude quaternion (body -> NED).
inline Mat3 body_to_ned(const Quat& q_nb) { return q_nb.normalized().toRotationMatrix(); }

// Quaternion body -> NED from Euler angles (yaw psi, pitch theta, roll phi;
// the aerospace 3-2-1 sequence).
inline Quat quat_from_euler(double roll_rad, double pitch_rad, double yaw_rad) {
  return Quat(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()) *
              Eigen::AngleAxisd(roll_rad, Vec3::UnitX()));
}

// Euler angles (roll, pitch, yaw) of a body -> NED quaternion.
inline Vec3 euler_from_quat(const Quat& q_nb) {
  const Mat3 c = q_nb.normalized().toRotationMatrix();
  const double pitch = std::asin(std::clamp(-c(2, 0), -1.0, 1.0));
  const double roll = std::atan2(c(2, 1), c(2, 2));
  const double yaw = std::atan2(c(1, 0), c(0, 0));
  return Vec3(roll, pitch, yaw);
}

// A body point -> earth NED position (CG position in NED added).
inline Vec3 body_point_to_earth(const Vec3& p_body, const Vec3& cg_ned_m, const Mat3& c_ned_body) {
  return cg_ned_m + c_ned_body * p_body;
}

// NED -> CFD frame (vectors and positions; the origins coincide).
inline Mat3 ned_to_cfd() { return Eigen::Vector3d(-1.0, 1.0, -1.0).asDiagonal(); }

}  // namespace pilcfd::fdm::frames
