#pragma once
// The ICAO standard atmosphere (ICAO Doc 7488), the one air of a run: the
// flight model's atmosphere (sim_server/fdm/atmosphere/atmosphere.hpp) and
// the CFD of a coupled case (cfd_cluster/config/case_config.cpp) both read
// it here, so a coupled run flies the rotor and its wake in the same air.
//
//   T = T0 + dT - 0.0065 h below 11 km, isothermal above (h capped at 20 km);
//   p from the hydrostatic law with the standard lapse (dT does not enter);
//   rho = p / (R T).
// A density altitude replaces the altitude for the density only (a hot-day /
// high-field condition): the air keeps the pressure of its geometric
// altitude and has the density of the density altitude, so its temperature
// is p / (R rho) (the gas law).
// Dynamic viscosity: Sutherland's law, mu = 1.458e-6 T^1.5 / (T + 110.4)
// (the constants of the standard atmosphere, ICAO Doc 7488 / US 1976).

#include <algorithm>
#include <cmath>
#include <optional>

namespace pilcfd::isa {

inline constexpr double t0_K = 288.15;
inline constexpr double p0_Pa = 101325.0;
inline constexpr double lapse_Kpm = 0.0065;
inline constexpr double r_air = 287.05287;  // J / (kg K)
inline constexpr double gamma_air = 1.4;
inline constexpr double g0 = 9.80665;
inline constexpr double tropopause_m = 11000.0;

struct Layer {
  double t_K;   // ISA + dT
  double p_Pa;  // of the standard temperature profile
};

// Temperature and pressure at a geometric altitude, m (capped at 20 km).
inline Layer at(double h_m, double dt_K = 0.0) {
  const double h = std::min(h_m, 20000.0);
  const double t_std = t0_K - lapse_Kpm * std::min(h, tropopause_m);
  double p = p0_Pa * std::pow(t_std / t0_K, g0 / (lapse_Kpm * r_air));
  if (h > tropopause_m) {
    p *= std::exp(-g0 * (h - tropopause_m) / (r_air * t_std));
  }
  return {t_std + dt_K, p};
}

// The air density at an altitude, or at a density altitude when one is given.
inline double density_kgpm3(double altitude_m, std::optional<double> density_altitude_m, double dt_K = 0.0) {
  if (density_altitude_m) {
    const Layer d = at(*density_altitude_m, 0.0);
    return d.p_Pa / (r_air * d.t_K);
  }
  const Layer s = at(altitude_m, dt_K);
  return s.p_Pa / (r_air * s.t_K);
}

// Sutherland's law, Pa s.
inline double dynamic_viscosity_Pas(double t_K) { return 1.458e-6 * t_K * std::sqrt(t_K) / (t_K + 110.4); }

struct Air {
  double density_kgpm3 = 0.0;
  double temperature_K = 0.0;             // p / (R rho)
  double kinematic_viscosity_m2ps = 0.0;  // mu(T) / rho
};

// The air at an altitude (and density altitude): what an incompressible CFD
// of a coupled case takes for its density and viscosity.
inline Air air(double altitude_m, std::optional<double> density_altitude_m) {
  Air a;
  a.density_kgpm3 = density_kgpm3(altitude_m, density_altitude_m);
  a.temperature_K = at(altitude_m).p_Pa / (r_air * a.density_kgpm3);
  a.kinematic_viscosity_m2ps = dynamic_viscosity_Pas(a.temperature_K) / a.density_kgpm3;
  return a;
}

}  // namespace pilcfd::isa
