#pragma once
// Command filters: they turn a step command into a smooth reference and its
// derivatives, which the inversion feeds forward (fdm.md: "command filters
// give y_cmd and its derivative"). Discretised exactly enough for the
// controller step (semi-implicit Euler on the filter states; the filter
// bandwidths are an order below 1/dt).

#include <algorithm>

namespace pilcfd::control {

// Second order: ref'' = wn^2 (cmd - ref) - 2 zeta wn ref', with a limit on ref'.
class SecondOrderFilter {
 public:
  SecondOrderFilter(double wn_radps, double zeta, double rate_limit)
      : m_wn(wn_radps), m_zeta(zeta), m_rate_limit(rate_limit) {}
  void reset(double value) {
    m_ref = value;
    m_rate = 0.0;
    m_accel = 0.0;
  }
  void update(double cmd, double dt_s) {
    m_accel = m_wn * m_wn * (cmd - m_ref) - 2.0 * m_zeta * m_wn * m_rate;
    double rate = std::clamp(m_rate + m_accel * dt_s, -m_rate_limit, m_rate_limit);
    m_accel = (rate - m_rate) / dt_s;  // what was actually applied
    m_rate = rate;
    m_ref += m_rate * dt_s;
  }
  double value() const { return m_ref; }
  double rate() const { return m_rate; }
  double accel() const { return m_accel; }

 private:
  double m_wn, m_zeta, m_rate_limit;
  double m_ref = 0.0, m_rate = 0.0, m_accel = 0.0;
};

// First order: ref' = (cmd - ref) / tau.
class FirstOrderFilter {
 public:
  explicit FirstOrderFilter(double tau_s) : m_tau(tau_s) {}
  void reset(double value) {
    m_ref = value;
    m_rate = 0.0;
  }
  void update(double cmd, double dt_s) {
    m_rate = (cmd - m_ref) / std::max(m_tau, dt_s);
    m_ref += m_rate * dt_s;
  }
  double value() const { return m_ref; }
  double rate() const { return m_rate; }

 private:
  double m_tau;
  double m_ref = 0.0, m_rate = 0.0;
};

}  // namespace pilcfd::control
