// Sample validation: every floating-point field that must be finite is
// checked, and bounded values against their documented range. A reader drops
// and counts a sample that fails; a writer refuses to send one.
#include <cmath>
#include <cstring>

#include "pilcfd/net/messages.hpp"

namespace pilcfd::net {

namespace {

using Reason = std::optional<std::string>;

Reason finite(double v, const char* field) {
  if (!std::isfinite(v)) {
    return std::string(field) + " is not finite";
  }
  return std::nullopt;
}

template <std::size_t N, class V>
Reason finite_array(const V (&v)[N], const char* field) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!std::isfinite(v[i])) {
      return std::string(field) + "[" + std::to_string(i) + "] is not finite";
    }
  }
  return std::nullopt;
}

Reason finite(const msg::Vec3f& v, const char* field) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
    return std::string(field) + " is not finite";
  }
  return std::nullopt;
}

Reason in_range(double v, double lo, double hi, const char* field) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    return std::string(field) + " = " + std::to_string(v) + " outside [" + std::to_string(lo) +
           ", " + std::to_string(hi) + "]";
  }
  return std::nullopt;
}

template <std::size_t N>
Reason terminated(const char (&s)[N], const char* field) {
  if (std::memchr(s, '\0', N) == nullptr) {
    return std::string(field) + " is not a terminated string";
  }
  return std::nullopt;
}

// True when every one of `n` floats is finite: the fast path of the bulk
// sequences (about 60,000 floats a RotorSources), with no strings built;
// only a sample that fails it is searched again for the reason.
// A float is finite when its exponent bits are not all set; tested on the
// bits so that the loop vectorises.
bool all_finite(const float* v, std::size_t n) {
  std::uint32_t all_set = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, v + i, sizeof bits);
    all_set |= static_cast<std::uint32_t>((bits & 0x7f800000u) == 0x7f800000u);
  }
  return all_set == 0;
}
static_assert(sizeof(msg::Vec3f) == 3 * sizeof(float), "Vec3f is three packed floats");

// First reason among several checks, in order.
template <class... R>
Reason first(R... reasons) {
  Reason out;
  ((out = out ? out : reasons), ...);
  return out;
}

}  // namespace

Reason validate(const msg::PilotInput& s) {
  return first(in_range(s.lateral, -1.0, 1.0, "lateral"),
               in_range(s.longitudinal, -1.0, 1.0, "longitudinal"),
               in_range(s.pedal, -1.0, 1.0, "pedal"), in_range(s.collective, 0.0, 1.0, "collective"),
               in_range(static_cast<double>(s.mode_request), 0, pilcfd_msg_MODE_RESET, "mode_request"));
}

Reason validate(const msg::AircraftState& s) {
  return first(finite_array(s.position_ned_m, "position_ned_m"), finite(s.latitude_deg, "latitude_deg"),
               finite(s.longitude_deg, "longitude_deg"), finite(s.altitude_msl_m, "altitude_msl_m"),
               finite(s.height_agl_m, "height_agl_m"),
               finite_array(s.velocity_ned_mps, "velocity_ned_mps"),
               finite_array(s.velocity_body_mps, "velocity_body_mps"),
               finite_array(s.quaternion_body_to_ned, "quaternion_body_to_ned"),
               finite_array(s.euler_rad, "euler_rad"), finite_array(s.body_rates_radps, "body_rates_radps"),
               finite_array(s.acceleration_body_mps2, "acceleration_body_mps2"),
               finite_array(s.controls_pct, "controls_pct"), finite(s.rotor_speed_radps, "rotor_speed_radps"),
               finite(s.main_rotor_thrust_N, "main_rotor_thrust_N"),
               finite(s.main_rotor_power_W, "main_rotor_power_W"),
               finite(s.cfd_staleness_s, "cfd_staleness_s"));
}

Reason validate(const msg::RotorSources& s) {
  if (auto r = first(finite_array(s.hub_position_cfd_m, "hub_position_cfd_m"),
                     finite_array(s.disk_normal_cfd, "disk_normal_cfd"),
                     in_range(s.search_radius_m, 0.0, 1e4, "search_radius_m"),
                     in_range(s.search_half_height_m, 0.0, 1e4, "search_half_height_m"))) {
    return r;
  }
  if (s.advance_ns < 0) {
    return std::string("advance_ns is negative");
  }
  if (s.source_floats._length % msg::k_floats_per_source != 0) {
    return "source_floats has " + std::to_string(s.source_floats._length) +
           " floats, not six per source point";
  }
  if (all_finite(s.source_floats._buffer, s.source_floats._length) &&
      all_finite(reinterpret_cast<const float*>(s.queries_cfd_m._buffer), 3u * s.queries_cfd_m._length)) {
    return std::nullopt;
  }
  for (uint32_t i = 0; i < msg::source_count(s); ++i) {
    const msg::SourcePoint p = msg::source_at(s, i);
    if (auto r = first(finite_array(p.position_cfd_m, "source_floats (position)"),
                       finite_array(p.force_cfd_N, "source_floats (force)"))) {
      return "source point " + std::to_string(i) + ": " + *r;
    }
  }
  for (uint32_t i = 0; i < s.queries_cfd_m._length; ++i) {
    if (auto r = finite(s.queries_cfd_m._buffer[i], "queries_cfd_m")) {
      return "query point " + std::to_string(i) + ": " + *r;
    }
  }
  return std::nullopt;
}

Reason validate(const msg::FlowSamples& s) {
  if (s.status == pilcfd_msg_FLOW_FAILED) {
    return std::nullopt;  // no velocities promised
  }
  if (all_finite(reinterpret_cast<const float*>(s.velocity_cfd_mps._buffer), 3u * s.velocity_cfd_mps._length)) {
    return std::nullopt;
  }
  for (uint32_t i = 0; i < s.velocity_cfd_mps._length; ++i) {
    if (auto r = finite(s.velocity_cfd_mps._buffer[i], "velocity_cfd_mps")) {
      return "query point " + std::to_string(i) + ": " + *r;
    }
  }
  return std::nullopt;
}

Reason validate(const msg::Telemetry& s) {
  if (auto r = first(terminated(s.process, "process"), terminated(s.status_text, "status_text"),
                     finite(s.step_time_p50_s, "step_time_p50_s"),
                     finite(s.step_time_p95_s, "step_time_p95_s"),
                     finite(s.step_time_p99_s, "step_time_p99_s"),
                     finite(s.step_time_max_s, "step_time_max_s"),
                     finite(s.real_time_factor, "real_time_factor"))) {
    return r;
  }
  for (uint32_t i = 0; i < s.counters._length; ++i) {
    if (auto r = terminated(s.counters._buffer[i].name, "counters.name")) {
      return r;
    }
  }
  return std::nullopt;
}

Reason validate(const msg::SimCommand& s) {
  return first(terminated(s.target, "target"), terminated(s.argument, "argument"),
               in_range(static_cast<double>(s.kind), 0, pilcfd_msg_CMD_STOP, "kind"));
}

// A probe's times are only compared with the requester's own clock: nothing
// to range-check beyond a counter that starts at 1.
Reason validate(const msg::ClockProbe& s) {
  if (s.probe_sequence == 0) return std::string("probe_sequence is 0 (counters start at 1)");
  return std::nullopt;
}

Reason validate(const msg::ClockReply& s) {
  if (auto r = first(terminated(s.host, "host"), terminated(s.process, "process"))) return r;
  if (s.probe_sequence == 0) return std::string("probe_sequence is 0 (counters start at 1)");
  // The replier took the probe before it wrote the reply, on one clock.
  if (s.t3_ns < s.t2_ns) return std::string("t3_ns is before t2_ns (the reply written before the probe was taken)");
  return std::nullopt;
}

}  // namespace pilcfd::net

namespace pilcfd::net {

Reason validate(const msg::AircraftStateInterop& s) {
  return first(finite_array(s.position_ned_m, "position_ned_m"), finite(s.latitude_deg, "latitude_deg"),
               finite(s.longitude_deg, "longitude_deg"), finite(s.altitude_msl_m, "altitude_msl_m"),
               finite(s.height_agl_m, "height_agl_m"),
               finite_array(s.velocity_ned_mps, "velocity_ned_mps"),
               finite_array(s.velocity_body_mps, "velocity_body_mps"),
               finite_array(s.quaternion_body_to_ned, "quaternion_body_to_ned"),
               finite_array(s.euler_rad, "euler_rad"), finite_array(s.body_rates_radps, "body_rates_radps"),
               finite_array(s.acceleration_body_mps2, "acceleration_body_mps2"),
               finite_array(s.controls_pct, "controls_pct"), finite(s.rotor_speed_radps, "rotor_speed_radps"),
               finite(s.main_rotor_thrust_N, "main_rotor_thrust_N"),
               finite(s.main_rotor_power_W, "main_rotor_power_W"),
               finite(s.cfd_staleness_s, "cfd_staleness_s"),
               in_range(s.phase, 0, pilcfd_msg_INTEROP_PHASE_ENDED, "phase"),
               in_range(s.inflow_source, 0, pilcfd_msg_INTEROP_INFLOW_BLENDING, "inflow_source"));
}

}  // namespace pilcfd::net
