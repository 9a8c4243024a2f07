#include "ig/decode_check.hpp"

#include <cmath>

#include "inceptor/fg_native_ctrls.hpp"
#include "ig/fg_native_fdm.hpp"
#include "ig/fg_rotor.hpp"
#include "ig/xplane_vehx.hpp"

namespace pilcfd::cockpit {

DecodeCheck decode_with_every_decoder(std::span<const std::uint8_t> datagram) {
  DecodeCheck c;
  auto note = [&c](bool ok, const std::string& error, const char* what) {
    if (ok) {
      ++c.accepted;
    } else if (error.empty()) {
      c.violation += std::string(what) + ": refused without saying why; ";
    }
  };
  auto ctrl = fg_ctrls::decode(datagram);
  note(ctrl.value.has_value(), ctrl.error, "fg_ctrls");
  if (ctrl.value) {
    const auto& v = *ctrl.value;
    if (!(std::abs(v.aileron) <= 1 && std::abs(v.elevator) <= 1 && std::abs(v.rudder) <= 1 && v.throttle >= 0 &&
          v.throttle <= 1 && v.num_engines <= fg_ctrls::k_max_engines)) {
      c.violation += "fg_ctrls: accepted a control out of range; ";
    }
  }
  auto fdm = fg_fdm::decode(datagram);
  note(fdm.value.has_value(), fdm.error, "fg_fdm");
  if (fdm.value && (!std::isfinite(fdm.value->latitude_rad) || fdm.value->num_wheels > fg_fdm::k_max_wheels ||
                    fdm.value->num_engines > fg_fdm::k_max_engines || fdm.value->num_tanks > fg_fdm::k_max_tanks)) {
    c.violation += "fg_fdm: accepted a non-finite position or a count above 4/4/3; ";
  }
  auto vx = vehx::decode(datagram);
  note(vx.value.has_value(), vx.error, "vehx");
  if (vx.value && !(std::abs(vx.value->latitude_deg) <= 90 && std::isfinite(vx.value->roll_deg))) {
    c.violation += "vehx: accepted an impossible latitude or a non-finite angle; ";
  }
  auto rotor = fg_rotor::decode(datagram);
  note(rotor.value.has_value(), rotor.error, "fg_rotor");
  if (rotor.value && !std::isfinite(rotor.value->rpm)) {
    c.violation += "fg_rotor: accepted a non-finite rpm; ";
  }
  return c;
}

}  // namespace pilcfd::cockpit
