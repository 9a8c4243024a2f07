#include "ig_outputs.hpp"

#include <chrono>
#include <span>

#include "ig/fg_native_fdm.hpp"
#include "ig/fg_rotor.hpp"
#include "ig/xplane_vehx.hpp"
#include "node_support.hpp"
#include "pilcfd/common/config.hpp"
#include "pilcfd/common/units.hpp"

namespace pilcfd::cockpit_app {

namespace u = pilcfd::units;
using cockpit::IgKind;

ImageGeneratorOutputs::ImageGeneratorOutputs(const NodeOptions& opt, const cockpit::Mapping* mapping,
                                             double render_delay_ms, boost::asio::io_context& io, net::Clock& clock)
    : m_io(io), m_clock(clock), m_render_delay_ms(render_delay_ms) {
  struct Spec {
    IgKind kind;
    std::string destination;
    double rate_hz;
    std::string where;
  };
  std::vector<Spec> specs;
  if (mapping != nullptr) {
    for (const auto& o : mapping->outputs) specs.push_back({o.kind, o.destination, o.rate_hz, mapping->origin + ": " + o.key});
  }
  for (const auto& d : opt.flightgear) specs.push_back({IgKind::flightgear, d, opt.ig_rate_hz, "--flightgear"});
  for (const auto& d : opt.flightgear_rotor) {
    specs.push_back({IgKind::flightgear_rotor, d, opt.ig_rate_hz, "--flightgear-rotor"});
  }
  for (const auto& d : opt.xplane) {
    // X-Plane listens on 49000; a bare host means that port.
    std::string dest = d.find(':') == std::string::npos ? d + ":" + std::to_string(cockpit::vehx::k_default_port) : d;
    specs.push_back({IgKind::xplane, dest, opt.ig_rate_hz, "--xplane"});
  }
  for (const auto& s : specs) {
    Output out;
    out.kind = s.kind;
    out.rate_hz = s.rate_hz;
    out.label = std::string(cockpit::ig_kind_name(s.kind)) + " " + s.destination;
    out.sender = std::make_unique<net::UdpSender>(m_io, endpoint_of(s.destination, s.where));
    m_outputs.push_back(std::move(out));
  }
  if (!opt.ig_log.empty()) {
    m_frame_log.reset(std::fopen(opt.ig_log.c_str(), "w"));
    if (!m_frame_log) throw config::ConfigError("--ig-log " + opt.ig_log + ": cannot write the file");
    std::fprintf(m_frame_log.get(), "wall_ns,latitude_deg,longitude_deg,altitude_msl_m,roll_deg,pitch_deg,heading_deg,"
                                    "rotor_rpm,blade1_deg\n");
  }
}

ImageGeneratorOutputs::~ImageGeneratorOutputs() = default;

void ImageGeneratorOutputs::start() {
  for (auto& o : m_outputs) {
    auto period = std::chrono::duration_cast<net::Nanoseconds>(std::chrono::duration<double>(1.0 / o.rate_hz));
    Output* p = &o;
    o.timer = std::make_unique<net::AsioPeriodicTimer>(m_io, m_clock, period, [this, p](net::Nanoseconds) { on_tick(*p); });
    o.timer->start();
  }
}

void ImageGeneratorOutputs::stop() {
  for (auto& o : m_outputs) {
    if (o.timer) o.timer->stop();
  }
}

void ImageGeneratorOutputs::on_tick(Output& out) {
  auto render_at = m_clock.now() - std::chrono::duration_cast<net::Nanoseconds>(
                                       std::chrono::duration<double, std::milli>(m_render_delay_ms));
  auto s = m_states.at(render_at.count());
  if (!s) return;  // no state yet
  cockpit::IgFrame f = cockpit::make_frame(s->state);
  switch (out.kind) {
    case IgKind::flightgear: {
      auto p = cockpit::fg_fdm::encode(f);
      out.sender->send(p);
      if (m_frame_log) {
        std::fprintf(m_frame_log.get(), "%lld,%.9f,%.9f,%.4f,%.5f,%.5f,%.5f,%.3f,%.3f\n",
                     static_cast<long long>(m_clock.now().count()), u::rad_to_deg(f.latitude_rad),
                     u::rad_to_deg(f.longitude_rad), f.altitude_msl_m, u::rad_to_deg(f.roll_rad),
                     u::rad_to_deg(f.pitch_rad), u::rad_to_deg(f.heading_rad),
                     f.rotor_speed_radps * 60.0 / (2.0 * u::pi), u::rad_to_deg(f.rotor_azimuth_rad));
      }
      break;
    }
    case IgKind::flightgear_rotor: {
      std::string line = cockpit::fg_rotor::encode(f);
      out.sender->send(std::span(reinterpret_cast<const std::uint8_t*>(line.data()), line.size()));
      break;
    }
    case IgKind::xplane: {
      auto p = cockpit::vehx::encode(f);
      out.sender->send(p);
      break;
    }
  }
}

std::uint64_t ImageGeneratorOutputs::packets_sent() const {
  std::uint64_t sent = 0;
  for (const auto& o : m_outputs) sent += o.sender->sent();
  return sent;
}

std::uint64_t ImageGeneratorOutputs::send_errors() const {
  std::uint64_t errors = 0;
  for (const auto& o : m_outputs) errors += o.sender->errors();
  return errors;
}

std::string ImageGeneratorOutputs::description() const {
  std::string outs;
  for (const auto& o : m_outputs) {
    outs += (outs.empty() ? "" : ", ") + o.label + " at " + format_number("%g", o.rate_hz) + " Hz";
  }
  return outs.empty() ? "none" : outs;
}

std::string ImageGeneratorOutputs::packets_sent_by_output() const {
  std::string sent;
  for (const auto& o : m_outputs) sent += ", " + o.label + " " + std::to_string(o.sender->sent()) + " packets";
  return sent;
}

}  // namespace pilcfd::cockpit_app
