#pragma once
// The main-rotor wash at an airframe control point, uncoupled mode
// (GENHEL interference tables, data/uh60a/README.md): the wash is a
// multiple of the rotor's mean induced velocity v_i, k_normal down the shaft
// and k_inplane along the downwind direction of the disk, both looked up
// against wake skew chi (deg) and longitudinal flapping a1s (deg).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fdm/core/table.hpp"

namespace pilcfd::fdm {

struct RotorWashInputs {
  double mean_induced_velocity_mps = 0.0;  // k_G lambda0 Omega R
  double wake_skew_deg = 0.0;
  double a1s_deg = 0.0;
  Eigen::Vector3d shaft_down_body = Eigen::Vector3d::UnitZ();   // z_s in body axes
  Eigen::Vector3d downwind_body = -Eigen::Vector3d::UnitX();    // in-plane, unit
  bool enabled = true;  // off when the CFD supplies the flow at the point
};

struct RotorWashTables {
  Table2D normal;   // (chi deg, a1s deg)
  Table2D inplane;

  // Air velocity of the wash at the point, body axes.
  Eigen::Vector3d velocity_body(const RotorWashInputs& in) const {
    if (!in.enabled) {
      return Eigen::Vector3d::Zero();
    }
    const double kn = normal(in.wake_skew_deg, in.a1s_deg);
    const double kp = inplane(in.wake_skew_deg, in.a1s_deg);
    return in.mean_induced_velocity_mps * (kn * in.shaft_down_body + kp * in.downwind_body);
  }
};

}  // namespace pilcfd::fdm
