#pragma once
// Outer loops for autopilot runs: they turn a position / trajectory target
// into the NLDI inner-loop commands (attitude, vertical speed, yaw rate).
//
// Horizontal: a desired acceleration in NED,
//   a = a_ref + Kp (p_ref - p) + Kd (v_ref - v) + Ki int(p_ref - p),
// rotated into the heading frame, becomes pitch and roll about the trim
// attitude of the present airspeed: theta = theta_trim - atan(a_fwd / g),
// phi = phi_trim + atan(a_right / g) (small-angle thrust vectoring; the inner
// loop absorbs the rest). Vertical: V_z = -v_ref_down - Kz (p_ref_down - p_down).
// Heading: r = psi_ref' + Kpsi wrap(psi_ref - psi).
// Gains place the horizontal error dynamics at s^2 + 2 zeta wn s + wn^2 (plus
// a slow integrator), an order slower than the attitude loop.

#include <Eigen/Dense>

#include "nldi.hpp"

namespace pilcfd::control {

// Where the aircraft is and how it moves over the earth (NED, m and m/s).
struct Kinematics {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  double heading_rad = 0.0;
};

// A point of a reference trajectory.
struct TrajectoryPoint {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_ned_mps2 = Eigen::Vector3d::Zero();
  double heading_rad = 0.0;
  double heading_rate_radps = 0.0;
};

struct GuidanceGains {
  double horizontal_wn_radps = 0.6;
  double horizontal_zeta = 1.0;
  double horizontal_integral_per_s2 = 0.02;
  double horizontal_integral_limit_m_s = 20.0;
  double vertical_gain_per_s = 0.8;
  double heading_gain_per_s = 1.0;
  double max_tilt_rad = 0.35;        // about 20 deg
  double max_vz_mps = 5.0;
  double max_yaw_rate_radps = 0.35;
};

class TrajectoryTracker {
 public:
  explicit TrajectoryTracker(double g_mps2, GuidanceGains gains = {}) : m_g(g_mps2), m_gains(gains) {}
  void reset() { m_integral.setZero(); }
  // `trim_roll_rad` / `trim_pitch_rad`: the trim attitude at the present airspeed.
  InnerCommand update(const Kinematics& k, const TrajectoryPoint& ref, double trim_roll_rad,
                      double trim_pitch_rad, double dt_s);
  const GuidanceGains& gains() const { return m_gains; }

 private:
  double m_g;
  GuidanceGains m_gains;
  Eigen::Vector2d m_integral = Eigen::Vector2d::Zero();
};

// Wraps an angle into (-pi, pi].
double wrap_pi(double a);

}  // namespace pilcfd::control
