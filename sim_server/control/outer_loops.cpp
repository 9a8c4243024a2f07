#include "outer_loops.hpp"

#include <algorithm>
#include <cmath>

namespace pilcfd::control {

double wrap_pi(double a) {
  constexpr double two_pi = 2.0 * 3.14159265358979323846;
  a = std::fmod(a + 3.14159265358979323846, two_pi);
  if (a < 0) {
    a += two_pi;
  }
  return a - 3.14159265358979323846;
}

InnerCommand TrajectoryTracker::update(const Kinematics& k, const TrajectoryPoint& ref, double trim_roll_rad,
                                       double trim_pitch_rad, double dt_s) {
  const GuidanceGains& g = m_gains;
  Eigen::Vector2d e_p = (ref.position_ned_m - k.position_ned_m).head<2>();
  Eigen::Vector2d e_v = (ref.velocity_ned_mps - k.velocity_ned_mps).head<2>();
  m_integral += e_p * dt_s;
  for (int i = 0; i < 2; ++i) {
    m_integral[i] = std::clamp(m_integral[i], -g.horizontal_integral_limit_m_s, g.horizontal_integral_limit_m_s);
  }
  double kp = g.horizontal_wn_radps * g.horizontal_wn_radps;
  double kd = 2.0 * g.horizontal_zeta * g.horizontal_wn_radps;
  Eigen::Vector2d a_ned = ref.acceleration_ned_mps2.head<2>() + kp * e_p + kd * e_v + g.horizontal_integral_per_s2 * m_integral;
  double ch = std::cos(k.heading_rad);
  double sh = std::sin(k.heading_rad);
  double a_fwd = ch * a_ned[0] + sh * a_ned[1];
  double a_right = -sh * a_ned[0] + ch * a_ned[1];

  InnerCommand cmd;
  cmd.pitch_rad = trim_pitch_rad + std::clamp(-std::atan(a_fwd / m_g), -g.max_tilt_rad, g.max_tilt_rad);
  cmd.roll_rad = trim_roll_rad + std::clamp(std::atan(a_right / m_g), -g.max_tilt_rad, g.max_tilt_rad);
  double e_down = ref.position_ned_m[2] - k.position_ned_m[2];
  cmd.vz_mps = std::clamp(-ref.velocity_ned_mps[2] - g.vertical_gain_per_s * e_down, -g.max_vz_mps, g.max_vz_mps);
  cmd.yaw_rate_radps = std::clamp(ref.heading_rate_radps + g.heading_gain_per_s * wrap_pi(ref.heading_rad - k.heading_rad),
                                  -g.max_yaw_rate_radps, g.max_yaw_rate_radps);
  return cmd;
}

}  // namespace pilcfd::control
