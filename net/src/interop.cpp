#include "pilcfd/net/interop.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pilcfd::net {

// The octets of the mirror are the enums' values (the IDL lists them twice:
// once as enumerators, once as constants a foreign tool can use).
static_assert(pilcfd_msg_INTEROP_PHASE_TRIM == pilcfd_msg_PHASE_TRIM);
static_assert(pilcfd_msg_INTEROP_PHASE_FREEZE == pilcfd_msg_PHASE_FREEZE);
static_assert(pilcfd_msg_INTEROP_PHASE_FREE_FLIGHT == pilcfd_msg_PHASE_FREE_FLIGHT);
static_assert(pilcfd_msg_INTEROP_PHASE_ENDED == pilcfd_msg_PHASE_ENDED);
static_assert(pilcfd_msg_INTEROP_INFLOW_PITT_PETERS == pilcfd_msg_INFLOW_PITT_PETERS);
static_assert(pilcfd_msg_INTEROP_INFLOW_AIRWAKE_DB == pilcfd_msg_INFLOW_AIRWAKE_DB);
static_assert(pilcfd_msg_INTEROP_INFLOW_CFD == pilcfd_msg_INFLOW_CFD);
static_assert(pilcfd_msg_INTEROP_INFLOW_BLENDING == pilcfd_msg_INFLOW_BLENDING);

namespace {
template <std::size_t N, class V>
void copy(V (&dst)[N], const V (&src)[N]) {
  for (std::size_t i = 0; i < N; ++i)
    dst[i] = src[i];
}
}  // namespace

msg::AircraftStateInterop interop_mirror(const msg::AircraftState& s) {
  msg::AircraftStateInterop m{};
  set_header(m, s.header);
  m.aircraft_id = s.aircraft_id;
  copy(m.position_ned_m, s.position_ned_m);
  m.latitude_deg = s.latitude_deg;
  m.longitude_deg = s.longitude_deg;
  m.altitude_msl_m = s.altitude_msl_m;
  m.height_agl_m = s.height_agl_m;
  copy(m.velocity_ned_mps, s.velocity_ned_mps);
  copy(m.velocity_body_mps, s.velocity_body_mps);
  copy(m.quaternion_body_to_ned, s.quaternion_body_to_ned);
  copy(m.euler_rad, s.euler_rad);
  copy(m.body_rates_radps, s.body_rates_radps);
  copy(m.acceleration_body_mps2, s.acceleration_body_mps2);
  copy(m.controls_pct, s.controls_pct);
  m.rotor_speed_radps = s.rotor_speed_radps;
  m.main_rotor_thrust_N = s.main_rotor_thrust_N;
  m.main_rotor_power_W = s.main_rotor_power_W;
  m.phase = static_cast<std::uint8_t>(s.phase);
  m.inflow_source = static_cast<std::uint8_t>(s.inflow_source);
  m.inceptor_hold = s.inceptor_hold;
  m.vortex_ring_warning = s.vortex_ring_warning;
  m.cfd_staleness_s = s.cfd_staleness_s;
  m.cfd_fallbacks = s.cfd_fallbacks;
  return m;
}

InteropRate::InteropRate(double rate_hz, double dt_s) : m_rate_hz(rate_hz), m_dt_s(dt_s) {
  if (!std::isfinite(dt_s) || dt_s <= 0)
    throw std::invalid_argument("InteropRate: dt_s must be positive");
  if (!std::isfinite(rate_hz) || rate_hz < 0 || rate_hz * dt_s > 1.0 + 1e-9) {
    throw std::invalid_argument("interop rate " + std::to_string(rate_hz) + " Hz outside [0, " +
                                std::to_string(1.0 / dt_s) + "] (0: off; at most one sample a step)");
  }
}

bool InteropRate::due(std::uint64_t k) const {
  if (!enabled() || k == 0)
    return false;
  // A small margin so that k dt rate landing on a whole number in exact
  // arithmetic counts as reaching it whatever the rounding of dt and rate.
  const auto n = [&](std::uint64_t i) {
    return std::floor(static_cast<double>(i) * m_dt_s * m_rate_hz + 1e-9);
  };
  return n(k) > n(k - 1);
}

}  // namespace pilcfd::net
