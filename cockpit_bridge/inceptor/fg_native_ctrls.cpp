#include "inceptor/fg_native_ctrls.hpp"

#include <algorithm>
#include <cmath>

namespace pilcfd::cockpit::fg_ctrls {

namespace {

// FlightGear clamps its controls to the range; a value a rounding step
// outside is accepted and clamped, anything further is a malformed packet.
constexpr double k_slack = 1e-6;

bool in_range(double v, double lo, double hi) { return std::isfinite(v) && v >= lo - k_slack && v <= hi + k_slack; }

}  // namespace

DecodeResult<Decoded> decode(std::span<const std::uint8_t> datagram) {
  using R = DecodeResult<Decoded>;
  if (datagram.size() != k_size) {
    return R::refuse("FlightGear native controls: " + std::to_string(datagram.size()) + " bytes, expected " +
                     std::to_string(k_size));
  }
  PacketReader r(datagram, ByteOrder::big);
  if (r.u32(off::version) != k_version) {
    return R::refuse("FlightGear native controls: version " + std::to_string(r.u32(off::version)) +
                     ", expected " + std::to_string(k_version));
  }
  Decoded d{r.f64(off::aileron), r.f64(off::elevator), r.f64(off::rudder), r.f64(off::throttle),
            r.u32(off::num_engines), r.u32(off::freeze)};
  if (d.num_engines > k_max_engines) {
    return R::refuse("FlightGear native controls: num_engines " + std::to_string(d.num_engines) + " exceeds " +
                     std::to_string(k_max_engines));
  }
  if (!in_range(d.aileron, -1, 1) || !in_range(d.elevator, -1, 1) || !in_range(d.rudder, -1, 1)) {
    return R::refuse("FlightGear native controls: aileron/elevator/rudder not finite within -1..1");
  }
  if (!in_range(d.throttle, 0, 1)) {
    return R::refuse("FlightGear native controls: throttle[0] not finite within 0..1");
  }
  d.aileron = std::clamp(d.aileron, -1.0, 1.0);
  d.elevator = std::clamp(d.elevator, -1.0, 1.0);
  d.rudder = std::clamp(d.rudder, -1.0, 1.0);
  d.throttle = std::clamp(d.throttle, 0.0, 1.0);
  return {d, {}};
}

}  // namespace pilcfd::cockpit::fg_ctrls
