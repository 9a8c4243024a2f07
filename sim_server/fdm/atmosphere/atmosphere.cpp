// Equations, their sources and sign conventions: see fdm/atmosphere/atmosphere.hpp
// (ISA, computed by pilcfd/common/isa.hpp, which the CFD of a coupled case reads too).
#include "fdm/atmosphere/atmosphere.hpp"

#include <cmath>

#include "pilcfd/common/isa.hpp"

namespace pilcfd::fdm {

Atmosphere::Outputs Atmosphere::evaluate(const Inputs& in) const {
  Outputs out;
  const isa::Layer s = isa::at(in.altitude_m, in.temperature_offset_K);
  out.temperature_K = s.t_K;
  out.pressure_Pa = s.p_Pa;
  out.speed_of_sound_mps = std::sqrt(isa::gamma_air * isa::r_air * s.t_K);
  out.density_kgpm3 = isa::density_kgpm3(in.altitude_m, in.density_altitude_m, in.temperature_offset_K);
  out.wind_ned_mps = in.wind_ned_mps;
  return out;
}

}  // namespace pilcfd::fdm
