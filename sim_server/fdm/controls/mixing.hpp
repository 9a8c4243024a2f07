#pragma once
// Component 2: control mixing. Pilot / controller commands in percent of
// travel are clamped to 0..100 % (the actuator limits) and mapped linearly to
// blade pitch (data/uh60a/README.md "Controls"):
//   collective   0 -> 100 %: theta_0 (blade root pitch, where twist is 0)
//   longitudinal 0 -> 100 %: theta_1s, the sin(psi) cyclic (0 % = full
//                forward stick: theta_1s < 0 lowers the pitch on the
//                advancing side and tilts the disk forward)
//   lateral      0 -> 100 %: theta_1c, the cos(psi) cyclic (0 % = full left)
//   pedal        0 -> 100 %: tail-rotor pitch at 0.75 R (0 % = full left
//                pedal, most tail-rotor thrust), plus the collective-to-tail
//                mixing: k (collective % - reference %), pitch added with
//                collective about a neutral collective position.
// Blade pitch at azimuth psi (psi from the tail, direction of rotation):
//   theta(psi) = theta_0 + theta_1c cos(psi + phase) + theta_1s sin(psi + phase)
// with the swashplate phase of the data set (-9.7 deg).

namespace pilcfd::fdm {

struct ControlsPct {
  double lateral = 50.0;
  double longitudinal = 50.0;
  double collective = 50.0;
  double pedal = 50.0;
};

struct BladePitch {
  double theta0_rad = 0.0;   // main rotor collective (root pitch)
  double theta1s_rad = 0.0;  // sin(psi) cyclic
  double theta1c_rad = 0.0;  // cos(psi) cyclic
  double tail_rad = 0.0;     // tail rotor pitch at 0.75 R
  ControlsPct clamped_pct;   // the commands after the actuator limits
};

class ControlMixing {
 public:
  struct Range {
    double at_0pct_deg = 0.0;
    double at_100pct_deg = 0.0;
  };
  struct Params {
    Range collective;
    Range longitudinal;
    Range lateral;
    Range tail;
    double collective_to_tail_deg_per_pct = 0.0;
    double collective_to_tail_reference_pct = 50.0;
  };
  using Inputs = ControlsPct;

  explicit ControlMixing(const Params& p) : m_p(p) {}
  BladePitch evaluate(const Inputs& in) const;
  const Params& params() const { return m_p; }

 private:
  Params m_p;
};

}  // namespace pilcfd::fdm
