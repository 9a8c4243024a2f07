#include "nldi.hpp"

#include <cmath>

namespace pilcfd::control {

Eigen::Vector4d controlled_variables(const State& x) {
  Eigen::Vector3d er = euler_rates(x);
  return {er[0], er[1], vertical_speed(x), x[R]};
}

NldiController::NldiController(MassProperties mp, double g_mps2, NldiGains gains, ControlLimits limits)
    : m_mp(mp),
      m_g(g_mps2),
      m_gains(gains),
      m_limits(limits),
      m_roll_filter(gains.attitude_filter_wn_radps, gains.attitude_filter_zeta, gains.attitude_rate_limit_radps),
      m_pitch_filter(gains.attitude_filter_wn_radps, gains.attitude_filter_zeta, gains.attitude_rate_limit_radps),
      m_vz_filter(gains.vz_filter_tau_s),
      m_yaw_filter(gains.yaw_filter_tau_s) {}

void NldiController::reset(const State& x) {
  m_roll_filter.reset(x[PHI]);
  m_pitch_filter.reset(x[THETA]);
  m_vz_filter.reset(vertical_speed(x));
  m_yaw_filter.reset(x[R]);
  m_filtered_rates = x.segment<3>(P);
  m_attitude_integral.setZero();
  m_vz_integral = 0.0;
  m_yaw_integral = 0.0;
}

Controls NldiController::update(const State& x_measured, const InnerCommand& cmd, const AeroModel& model,
                                double dt_s) {
  const NldiGains& k = m_gains;
  // Body rates through the rotor-vibration filter (see rate_filter_tau_s).
  m_filtered_rates += (x_measured.segment<3>(P) - m_filtered_rates) * (dt_s / (k.rate_filter_tau_s + dt_s));
  State x = x_measured;
  x.segment<3>(P) = m_filtered_rates;
  m_roll_filter.update(cmd.roll_rad, dt_s);
  m_pitch_filter.update(cmd.pitch_rad, dt_s);
  m_vz_filter.update(cmd.vz_mps, dt_s);
  m_yaw_filter.update(cmd.yaw_rate_radps, dt_s);

  Eigen::Vector4d y_cmd(m_roll_filter.rate(), m_pitch_filter.rate(), m_vz_filter.value(), m_yaw_filter.value());
  Eigen::Vector4d y_cmd_dot(m_roll_filter.accel(), m_pitch_filter.accel(), m_vz_filter.rate(), m_yaw_filter.rate());
  Eigen::Vector4d y = controlled_variables(x);
  Eigen::Vector4d e = y_cmd - y;
  Eigen::Vector2d e_att(m_roll_filter.value() - x[PHI], m_pitch_filter.value() - x[THETA]);

  // Gains from the pole placement of the file comment.
  double wn = k.attitude_wn_radps;
  double a = k.attitude_integral_pole_radps;
  double kp_att = 2.0 * k.attitude_zeta * wn + a;
  double ki_att = wn * wn + 2.0 * k.attitude_zeta * wn * a;
  double kii_att = wn * wn * a;
  double kp_vz = k.vz_bandwidth_radps + k.vz_integral_pole_radps;
  double ki_vz = k.vz_bandwidth_radps * k.vz_integral_pole_radps;
  double kp_r = k.yaw_bandwidth_radps + k.yaw_integral_pole_radps;
  double ki_r = k.yaw_bandwidth_radps * k.yaw_integral_pole_radps;

  Eigen::Vector4d nu;
  nu[0] = kp_att * e[0] + ki_att * e_att[0] + kii_att * m_attitude_integral[0];
  nu[1] = kp_att * e[1] + ki_att * e_att[1] + kii_att * m_attitude_integral[1];
  nu[2] = kp_vz * e[2] + ki_vz * m_vz_integral;
  nu[3] = kp_r * e[3] + ki_r * m_yaw_integral;

  // f(x) and g(x): the aerodynamic model split into its control-free part
  // and its control matrix.
  AeroAccel alpha_free = model.alpha0 + model.ax * (x - model.x_trim) - model.bu * model.u_trim_pct;
  State f = derivative_with_aero(x, alpha_free, m_mp, m_g);
  Eigen::Matrix<double, 9, 4> g = Eigen::Matrix<double, 9, 4>::Zero();
  g.topRows<6>() = model.bu;

  // H = dh/dx by central differences: h is a handful of trigonometric terms.
  Eigen::Matrix<double, 4, 9> h_jac;
  for (int j = 0; j < 9; ++j) {
    double step = 1e-6 * std::max(1.0, std::abs(x[j]));
    State xp = x;
    State xm = x;
    xp[j] += step;
    xm[j] -= step;
    h_jac.col(j) = (controlled_variables(xp) - controlled_variables(xm)) / (2.0 * step);
  }
  Eigen::Vector4d big_f = h_jac * f;
  Eigen::Matrix4d big_g = h_jac * g;
  Eigen::JacobiSVD<Eigen::Matrix4d> svd(big_g);
  m_status.g_condition = svd.singularValues()(0) / std::max(svd.singularValues()(3), 1e-300);

  Controls u = big_g.fullPivLu().solve(y_cmd_dot + nu - big_f);
  m_status.u_unclamped_pct = u;
  bool saturated = false;
  for (int i = 0; i < 4; ++i) {
    double clamped = std::clamp(u[i], m_limits.min_pct, m_limits.max_pct);
    saturated = saturated || clamped != u[i];
    u[i] = clamped;
  }
  m_status.saturated = saturated;
  m_status.y = y;
  m_status.y_cmd = y_cmd;

  // Conditional integration: hold every integrator while a control is at its limit.
  if (!saturated) {
    auto bounded = [](double v, double lim) { return std::clamp(v, -lim, lim); };
    m_attitude_integral[0] = bounded(m_attitude_integral[0] + e_att[0] * dt_s, k.attitude_integral_limit_rads);
    m_attitude_integral[1] = bounded(m_attitude_integral[1] + e_att[1] * dt_s, k.attitude_integral_limit_rads);
    m_vz_integral = bounded(m_vz_integral + e[2] * dt_s, k.vz_integral_limit_m);
    m_yaw_integral = bounded(m_yaw_integral + e[3] * dt_s, k.yaw_integral_limit_rad);
  }
  return u;
}

}  // namespace pilcfd::control
