#pragma once
// Component 1: atmosphere. ISA troposphere and lower stratosphere
// (ICAO Doc 7488, computed in pilcfd/common/isa.hpp: the one air of a run,
// which the CFD of a coupled case reads too): T = T0 + dT - 0.0065 h below 11 km, isothermal above,
// p from the hydrostatic law with the standard lapse, rho = p / (R T),
// a = sqrt(gamma R T). An optional density altitude replaces the altitude
// for the density only (a hot-day / high-field condition). Wind is a steady
// NED vector (the air's velocity over the ground); turbulence and the
// one-way airwake enter through the external-velocity inputs of the model.

#include <Eigen/Core>
#include <cmath>
#include <optional>

namespace pilcfd::fdm {

class Atmosphere {
 public:
  struct Inputs {
    double altitude_m = 0.0;                       // geometric altitude of the CG, m
    std::optional<double> density_altitude_m;      // replaces altitude for rho
    double temperature_offset_K = 0.0;             // ISA + dT
    Eigen::Vector3d wind_ned_mps = Eigen::Vector3d::Zero();  // air velocity over ground
  };
  struct Outputs {
    double density_kgpm3 = 0.0;
    double pressure_Pa = 0.0;
    double temperature_K = 0.0;
    double speed_of_sound_mps = 0.0;
    Eigen::Vector3d wind_ned_mps = Eigen::Vector3d::Zero();
  };

  static constexpr double sea_level_density_kgpm3 = 1.225;

  Outputs evaluate(const Inputs& in) const;
};

// A steady horizontal wind as the air's NED velocity, from its speed and the
// direction it blows from (meteorological convention, rad from true north).
inline Eigen::Vector3d wind_from(double speed_mps, double from_rad) {
  return {-speed_mps * std::cos(from_rad), -speed_mps * std::sin(from_rad), 0.0};
}

}  // namespace pilcfd::fdm
