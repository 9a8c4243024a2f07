#pragma once
// The interop profile (docs/deploy.md "Foreign DDS readers"): AircraftState
// mirrored into AircraftStateInterop (idl/interop_state.idl), the @final,
// enum-free type that other vendors' DDS tools read, and the choice of the
// steps that publish it at a lower rate than the state stream.

#include <cstdint>

#include "pilcfd/net/messages.hpp"

namespace pilcfd::net {

// Every field of the mirror from the state (the header's four fields
// included; the enums as their octet values).
msg::AircraftStateInterop interop_mirror(const msg::AircraftState& s);

// Which steps of a fixed-step run publish at `rate_hz` (0: none): step k
// (from 1) publishes when floor(k dt rate) has grown since step k-1, so a run
// of T s publishes floor(T rate) samples, evenly spaced, whatever dt is.
class InteropRate {
 public:
  // rate_hz in [0, 1 / dt_s]; anything else throws std::invalid_argument.
  InteropRate(double rate_hz, double dt_s);
  bool enabled() const { return m_rate_hz > 0; }
  // True when step `k` (1, 2, ...) publishes.
  bool due(std::uint64_t k) const;

 private:
  double m_rate_hz;
  double m_dt_s;
};

}  // namespace pilcfd::net
