#pragma once
// Non-linear dynamic inversion inner loop (fdm.md, "NLDI controller").
//
// Model: x' = f(x) + g(x) u, with the exact rigid-body equations of
// rigid_body.hpp and the aerodynamic accelerations of the scheduled linear
// model (linear_model.hpp). Controlled variables
//   y = h(x) = (phi', theta', V_z, r),
// each of relative degree one in the controls. With H = dh/dx,
//   y' = F(x) + G(x) u,  F = H f,  G = H g,
// the law is u = G^-1 (y_cmd' + nu - F), nu = K_PID e, e = y_cmd - y.
// Roll and pitch: the error on the rate, its integral (the attitude error) and
// the integral of that, with gains placing the error dynamics at
// (s^2 + 2 zeta wn s + wn^2)(s + a): attitude command / attitude hold.
// Vertical speed and yaw rate: proportional + integral, poles (s + b)(s + c).
// Measured body rates pass a first-order filter first (rate_filter_tau_s).
// Limits: the controls are clamped to 0..100 %; while any control is at a
// limit the integrators hold (conditional integration) and each integrator
// has its own bound.

#include "command_filter.hpp"
#include "linear_model.hpp"
#include "rigid_body.hpp"

namespace pilcfd::control {

struct NldiGains {
  double attitude_wn_radps = 2.0;
  double attitude_zeta = 0.9;
  double attitude_integral_pole_radps = 0.4;
  double vz_bandwidth_radps = 1.5;
  double vz_integral_pole_radps = 0.3;
  double yaw_bandwidth_radps = 2.0;
  double yaw_integral_pole_radps = 0.3;
  // Command filters.
  double attitude_filter_wn_radps = 4.0;
  double attitude_filter_zeta = 1.0;
  double attitude_rate_limit_radps = 0.6;
  double vz_filter_tau_s = 0.6;
  double yaw_filter_tau_s = 0.3;
  // First-order filter on the measured body rates. They carry the rotor's
  // 4/rev vibration (108 rad/s) and the quasi-static linear models know
  // nothing of the flap lag; without it the pitch loop of the UH-60A model
  // rings at about 35 rad/s for attitude bandwidths above 1.5 rad/s. 0.04 s
  // keeps the loop stable to wn = 2.5 rad/s (measured with hover_hold).
  double rate_filter_tau_s = 0.04;
  // Integrator bounds.
  double attitude_integral_limit_rads = 2.0;
  double vz_integral_limit_m = 5.0;
  double yaw_integral_limit_rad = 0.5;
};

struct ControlLimits {
  double min_pct = 0.0;
  double max_pct = 100.0;
};

// Inner-loop commands: attitude (rad), vertical speed positive up (m/s), yaw rate (rad/s).
struct InnerCommand {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double vz_mps = 0.0;
  double yaw_rate_radps = 0.0;
};

// What the inner loop did on its last step, for logs and tests.
struct NldiStatus {
  Eigen::Vector4d y = Eigen::Vector4d::Zero();      // (phi', theta', V_z, r)
  Eigen::Vector4d y_cmd = Eigen::Vector4d::Zero();
  Controls u_unclamped_pct = Controls::Zero();
  bool saturated = false;
  double g_condition = 0.0;  // condition number of G
};

class NldiController {
 public:
  NldiController(MassProperties mp, double g_mps2, NldiGains gains = {}, ControlLimits limits = {});

  // Starts from a state without a transient: filters at the present attitude,
  // vertical speed and yaw rate, integrators at zero.
  void reset(const State& x);
  // One controller step of dt_s with the aerodynamic model for the present
  // flight condition; returns the controls (%).
  Controls update(const State& x, const InnerCommand& cmd, const AeroModel& model, double dt_s);

  const NldiStatus& status() const { return m_status; }
  const NldiGains& gains() const { return m_gains; }

 private:
  MassProperties m_mp;
  double m_g;
  NldiGains m_gains;
  ControlLimits m_limits;
  SecondOrderFilter m_roll_filter, m_pitch_filter;
  FirstOrderFilter m_vz_filter, m_yaw_filter;
  Eigen::Vector3d m_filtered_rates = Eigen::Vector3d::Zero();
  Eigen::Vector2d m_attitude_integral = Eigen::Vector2d::Zero();
  double m_vz_integral = 0.0;
  double m_yaw_integral = 0.0;
  NldiStatus m_status;
};

// y = h(x) = (phi', theta', V_z, r).
Eigen::Vector4d controlled_variables(const State& x);

}  // namespace pilcfd::control
