#pragma once
// Component 6: fuselage aerodynamics (GENHEL tables, NASA CR-166309).
// Tables in ft^2 / ft^3 per unit dynamic pressure about the fuselage
// reference point; wind-axes drag and lift vs angle of attack
// alpha = atan2(w, u), side force, roll and yaw moments and a lift increment
// vs psi = -beta (beta = asin(v / V)), drag and pitch increments vs |psi|.
// Body-axes signs: side force +y, roll right wing down, pitch nose up, yaw
// nose right. Local flow: V_a = V_point - (wash + external air velocity).
// Below the fade speed the loads fade out with a smoothstep of V_a (the
// angles are meaningless at rest); the rotor wash keeps V_a large in hover,
// so the download remains.

#include <Eigen/Core>

#include "fdm/airframe/rotor_wash.hpp"
#include "fdm/core/table.hpp"

namespace pilcfd::fdm {

class Fuselage {
 public:
  struct Params {
    Table1D drag_ft2, lift_ft2, pitch_ft3;          // vs alpha deg
    Table1D side_ft2, roll_ft3, yaw_ft3, dlift_ft2; // vs psi deg
    Table1D ddrag_ft2, dpitch_ft3;                  // vs |psi| deg
    RotorWashTables wash;
    Eigen::Vector3d reference_body_m = Eigen::Vector3d::Zero();
    double fade_speed_mps = 7.62;
  };
  struct Inputs {
    Eigen::Vector3d point_velocity_air_body_mps = Eigen::Vector3d::Zero();  // V_cg + w x r - wind
    Eigen::Vector3d external_air_velocity_body_mps = Eigen::Vector3d::Zero();
    RotorWashInputs wash;
    double density_kgpm3 = 1.225;
  };
  struct Outputs {
    Eigen::Vector3d force_body_N = Eigen::Vector3d::Zero();
    Eigen::Vector3d moment_body_Nm = Eigen::Vector3d::Zero();  // about the CG
    double alpha_deg = 0.0;
    double beta_deg = 0.0;
    double local_speed_mps = 0.0;
  };

  explicit Fuselage(Params p) : m_p(std::move(p)) {}
  Outputs evaluate(const Inputs& in) const;
  const Params& params() const { return m_p; }

 private:
  Params m_p;
};

// Smooth fade 0 -> 1 over speed 0 -> v_fade (smoothstep).
double low_speed_fade(double speed_mps, double fade_speed_mps);

}  // namespace pilcfd::fdm
