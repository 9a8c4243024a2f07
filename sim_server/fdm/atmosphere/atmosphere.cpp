// Equations, their sources and sign conventions: see fdm/atmosphere/atmosphere.hpp (ISA).
#include "fdm/atmosphere/atmosphere.hpp"

#include <algorithm>
#include <cmath>

namespace pilcfd::fdm {

namespace {
constexpr double t0_K = 288.15;
constexpr double p0_Pa = 101325.0;
constexpr double lapse_Kpm = 0.0065;
constexpr double r_air = 287.05287;
constexpr double gamma_air = 1.4;
constexpr double g0 = 9.80665;
constexpr double tropopause_m = 11000.0;

struct Isa {
  double t_K;
  double p_Pa;
};

Isa isa(double h_m, double dt_K) {
  const double h = std::min(h_m, 20000.0);
  const double t_std = t0_K - lapse_Kpm * std::min(h, tropopause_m);
  double p = p0_Pa * std::pow(t_std / t0_K, g0 / (lapse_Kpm * r_air));
  if (h > tropopause_m) {
    p *= std::exp(-g0 * (h - tropopause_m) / (r_air * t_std));
  }
  return {t_std + dt_K, p};
}
}  // namespace

Atmosphere::Outputs Atmosphere::evaluate(const Inputs& in) const {
  Outputs out;
  const Isa s = isa(in.altitude_m, in.temperature_offset_K);
  out.temperature_K = s.t_K;
  out.pressure_Pa = s.p_Pa;
  out.speed_of_sound_mps = std::sqrt(gamma_air * r_air * s.t_K);
  if (in.density_altitude_m) {
    const Isa d = isa(*in.density_altitude_m, 0.0);
    out.density_kgpm3 = d.p_Pa / (r_air * d.t_K);
  } else {
    out.density_kgpm3 = s.p_Pa / (r_air * s.t_K);
  }
  out.wind_ned_mps = in.wind_ned_mps;
  return out;
}

}  // namespace pilcfd::fdm
