#pragma once
// Component 7: empennage, each surface a single control point
// (GENHEL, NASA CR-166309; tables and schedule in data/uh60a/README.md).
//
// Stabilator: local flow V_a = V_point - (rotor wash from the stabilator
// interference tables + external air velocity); local angle
// alpha_l = atan2(w, u) minus the fuselage downwash (table vs the fuselage
// angle of attack), dynamic pressure times the q-ratio table (vs the
// fuselage angle of attack), surface angle alpha_s = alpha_l + i with the
// incidence i positive trailing edge down. Lift perpendicular to the local
// flow in the body x-z plane, drag along it.
// Incidence schedule (deg, Veq in kt, C collective %, q pitch rate deg/s):
//   i = clamp(42 + dC + dV + 0.16 q, -8, 39),
//   dC = -clamp(Veq - 30, 0, 50) (0.67 + 0.003286 (clamp(70 - C, 0, 20) + clamp(50 - C, 0, 50))),
//   dV = -0.1119 clamp(Veq - 80, 0, 67);
// the lateral-acceleration term of the data README is left out (it needs the
// body acceleration inside the derivative). Servo 1/(0.0254 s^2 + 0.223 s + 1)
// with the incidence rate limited to 7 deg/s: states position and rate.
//
// Vertical fin: sideslip at the fin beta_f = asin(v/V) + sidewash(beta),
// q ratio vs beta, cd and cy tables; the table's cy is positive toward the
// left (cy(0) = -0.06 is the camber that pushes the tail right and unloads
// the tail rotor), so the side force is -q S cy along body y.

#include <Eigen/Core>

#include "fdm/airframe/rotor_wash.hpp"
#include "fdm/core/table.hpp"

namespace pilcfd::fdm {

class Empennage {
 public:
  struct Params {
    // stabilator
    double stab_area_m2 = 0.0;
    Eigen::Vector3d stab_body_m = Eigen::Vector3d::Zero();
    Table1D stab_cl, stab_cd;           // vs alpha deg
    Table1D stab_downwash_deg;          // vs fuselage alpha deg
    Table1D stab_q_ratio;               // vs fuselage alpha deg
    RotorWashTables stab_wash;
    double servo_a_s2 = 0.0254;
    double servo_b_s = 0.223;
    double servo_rate_limit_degps = 7.0;
    // fin
    double fin_area_m2 = 0.0;
    Eigen::Vector3d fin_body_m = Eigen::Vector3d::Zero();
    Table1D fin_cy, fin_cd;             // vs beta deg
    Table1D fin_q_ratio;                // vs beta deg
    Table1D fin_sidewash_deg;           // vs beta deg
  };
  struct Inputs {
    Eigen::Vector3d stab_velocity_air_body_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d fin_velocity_air_body_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d stab_external_air_velocity_body_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d fin_external_air_velocity_body_mps = Eigen::Vector3d::Zero();
    RotorWashInputs wash;  // the stabilator's own tables are used
    double fuselage_alpha_deg = 0.0;
    double density_kgpm3 = 1.225;
    // schedule
    double equivalent_airspeed_kt = 0.0;
    double collective_pct = 50.0;
    double pitch_rate_degps = 0.0;
    // servo states
    double incidence_deg = 0.0;
    double incidence_rate_degps = 0.0;
  };
  struct Outputs {
    Eigen::Vector3d force_body_N = Eigen::Vector3d::Zero();
    Eigen::Vector3d moment_body_Nm = Eigen::Vector3d::Zero();  // about the CG
    Eigen::Vector3d stab_force_body_N = Eigen::Vector3d::Zero();
    Eigen::Vector3d fin_force_body_N = Eigen::Vector3d::Zero();
    double incidence_command_deg = 0.0;
    double incidence_dot_degps = 0.0;
    double incidence_rate_dot_degps2 = 0.0;
  };

  explicit Empennage(Params p) : m_p(std::move(p)) {}
  Outputs evaluate(const Inputs& in) const;
  static double scheduled_incidence_deg(double veq_kt, double collective_pct, double pitch_rate_degps);
  const Params& params() const { return m_p; }

 private:
  Params m_p;
};

}  // namespace pilcfd::fdm
