// pilcfd-cockpit run mode: the cockpit node. One Asio io_context on the main
// thread runs everything that has a period:
//   inceptor   every 20 ms on absolute deadlines (net::AsioPeriodicTimer):
//              script -> virtual joystick, SDL update and hot-plug events,
//              read, map and shape, PilotInput written with its sample time
//   image generators, each at its own rate: the state a fixed delay behind
//              the clock, interpolated, encoded and sent by UDP
//   telemetry  every 100 ms, a Telemetry sample every 0.5 s
// and the UDP receive of FlightGear's controls stream. AircraftState is read
// on a second thread that sleeps on a DDS WaitSet and posts each state to
// the io_context (readers never call back into the loop). Every wait sleeps:
// Asio's epoll, the WaitSet, nothing polls.
#include "node.hpp"

#include <utility>  // before Asio: C++20 coroutine support in Boost 1.74 needs it
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "inceptor/fg_native_ctrls.hpp"
#include "ig/fg_native_fdm.hpp"
#include "ig/fg_rotor.hpp"
#include "ig/state_buffer.hpp"
#include "ig/xplane_vehx.hpp"
#include "inceptor/mapping.hpp"
#include "inceptor/pilot_script.hpp"
#include "inceptor/shaping.hpp"
#include "pilcfd/common/config.hpp"
#include "pilcfd/common/units.hpp"
#include "pilcfd/net/asio_timer.hpp"
#include "pilcfd/net/entities.hpp"
#include "pilcfd/net/telemetry.hpp"
#include "pilcfd/net/udp.hpp"
#include "sdl_inceptor.hpp"
#include "stats/percentiles.hpp"
#include "virtual_mapping.hpp"

namespace pilcfd::cockpit_app {

namespace asio = boost::asio;
namespace u = pilcfd::units;
using namespace std::chrono_literals;
using cockpit::Control;
using cockpit::IgKind;
using cockpit::ModeButton;

namespace {

constexpr net::Nanoseconds k_sample_period = 20ms;
constexpr double k_default_ig_delay_ms = 20.0;
// FlightGear sends its controls at the rate it is told (50 Hz typically);
// a stream silent for this long is a lost inceptor.
constexpr net::Nanoseconds k_fg_stream_timeout = 250ms;
// A state whose source wall time is further than this from our clock at
// arrival comes from another host's clock: it is timed by its arrival.
constexpr net::Nanoseconds k_clock_mismatch = 1s;
// The flight model's step (AircraftState period), the phase-lock tolerance
// and how often the schedule may be moved.
constexpr net::Nanoseconds k_state_period = 10ms;
constexpr net::Nanoseconds k_phase_tolerance = 1ms;
constexpr net::Nanoseconds k_relock_interval = 2s;

double seconds(net::Nanoseconds d) { return std::chrono::duration<double>(d).count(); }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

cockpit::IgState to_ig_state(const msg::AircraftState& s) {
  cockpit::IgState g;
  g.time_ns = s.header.source_wall_time_ns;
  g.sim_time_s = static_cast<double>(s.header.sim_time_ns) * 1e-9;
  g.latitude_deg = s.latitude_deg;
  g.longitude_deg = s.longitude_deg;
  g.altitude_msl_m = s.altitude_msl_m;
  g.height_agl_m = s.height_agl_m;
  for (int i = 0; i < 3; ++i) {
    g.velocity_ned_mps[i] = s.velocity_ned_mps[i];
    g.velocity_body_mps[i] = s.velocity_body_mps[i];
    g.body_rates_radps[i] = s.body_rates_radps[i];
    g.acceleration_body_mps2[i] = s.acceleration_body_mps2[i];
  }
  for (int i = 0; i < 4; ++i) {
    g.quaternion_body_to_ned[i] = s.quaternion_body_to_ned[i];
    g.controls_pct[i] = s.controls_pct[i];
  }
  g.rotor_speed_radps = s.rotor_speed_radps;
  return g;
}

pilcfd_msg_ModeRequest mode_of(ModeButton b) {
  switch (b) {
    case ModeButton::freeze: return pilcfd_msg_MODE_FREEZE;
    case ModeButton::fly: return pilcfd_msg_MODE_FLY;
    case ModeButton::trim: return pilcfd_msg_MODE_TRIM;
    case ModeButton::reset: return pilcfd_msg_MODE_RESET;
  }
  return pilcfd_msg_MODE_NONE;
}

struct IgOutput {
  IgKind kind;
  std::string label;  // "flightgear 127.0.0.1:5500"
  double rate_hz;
  std::unique_ptr<net::UdpSender> sender;
  std::unique_ptr<net::AsioPeriodicTimer> timer;
};

// The endpoint of a destination, or an error naming where it came from.
asio::ip::udp::endpoint endpoint_of(const std::string& text, const std::string& where) {
  try {
    return net::parse_udp_endpoint(text);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(where + ": " + e.what());
  }
}

// What one inceptor sample says, whatever the source.
struct Sample {
  std::array<double, 4> control{0.0, 0.0, 0.5, 0.0};  // by Control, shaped
  std::uint32_t buttons = 0;
  pilcfd_msg_ModeRequest mode = pilcfd_msg_MODE_NONE;
  bool lost = true;
  std::int64_t sample_time_ns = 0;
};

class CockpitNode {
 public:
  explicit CockpitNode(const NodeOptions& opt);
  ~CockpitNode();
  int run();

 private:
  void load_inputs();
  void make_outputs();
  void open_inceptor();
  void handle_hotplug(const SdlJoysticks::HotPlug& ev, bool at_start);
  void on_inceptor_tick(net::Nanoseconds due);
  void check_phase(net::Nanoseconds due);
  Sample sample_sdl();
  Sample sample_fg_controls();
  void on_ig_tick(IgOutput& out);
  void on_fg_controls(std::span<const std::uint8_t> datagram);
  void on_telemetry_tick();
  void read_states();
  void stop(const char* why);
  void report(const std::string& what);

  NodeOptions m_opt;
  std::optional<cockpit::Mapping> m_mapping;
  std::optional<cockpit::PilotScript> m_script;
  double m_ig_delay_ms = k_default_ig_delay_ms;

  asio::io_context m_io;
  net::SteadyClock m_clock;
  net::Participant m_participant{"pilcfd-cockpit"};
  net::Topic<msg::PilotInput> m_pilot_topic{m_participant};
  net::Topic<msg::AircraftState> m_state_topic{m_participant};
  std::unique_ptr<net::Writer<msg::PilotInput>> m_pilot_writer;
  net::Reader<msg::AircraftState> m_state_reader{m_participant, m_state_topic};
  net::WaitSet m_waitset{m_participant};
  net::TelemetryPublisher m_telemetry{m_participant, m_clock};
  asio::signal_set m_signals{m_io, SIGINT, SIGTERM};
  asio::steady_timer m_duration_timer{m_io};
  std::unique_ptr<net::AsioPeriodicTimer> m_inceptor_timer;
  std::unique_ptr<net::AsioPeriodicTimer> m_telemetry_timer;
  std::vector<IgOutput> m_outputs;
  std::FILE* m_ig_log = nullptr;

  // Inceptor: SDL (a device, maybe a scripted virtual one) or FlightGear's stream.
  std::unique_ptr<SdlJoysticks> m_sdl;
  std::unique_ptr<Inceptor> m_inceptor;
  std::unique_ptr<VirtualStick> m_virtual;
  std::unique_ptr<net::UdpReceiver> m_fg_receiver;
  std::optional<cockpit::fg_ctrls::Decoded> m_fg_last;
  net::Nanoseconds m_fg_last_at{0};
  std::uint32_t m_fg_last_freeze = 0;
  std::array<bool, 4> m_last_mode_buttons{};
  Sample m_last;
  net::Nanoseconds m_start{0};
  net::Nanoseconds m_last_sample_time{0};
  std::string m_status;

  cockpit::StateBuffer m_states;
  // Phase lock of the inceptor schedule to the flight model's steps.
  cockpit::PeriodicPhase m_sim_phase{k_state_period.count()};
  asio::steady_timer m_relock_timer{m_io};
  net::Nanoseconds m_last_relock{0};
  bool m_relocking = false;
  std::uint64_t m_relocks = 0;
  std::int64_t m_newest_sim_time_ns = 0;
  std::thread m_reader_thread;
  std::atomic<bool> m_stopping{false};
  std::atomic<std::uint64_t> m_clock_mismatches{0};

  // Counters (Telemetry, and the summary at exit).
  std::uint64_t m_samples = 0;
  std::uint64_t m_states_received = 0;
  std::uint64_t m_rejected_packets = 0;
  std::uint64_t m_unknown_devices = 0;
  std::uint64_t m_device_losses = 0;
  std::uint64_t m_device_returns = 0;
  std::uint64_t m_missed_reported = 0;
  double m_max_period_s = 0.0;
};

CockpitNode::CockpitNode(const NodeOptions& opt) : m_opt(opt) {
  // Everything the user gave is read and checked before anything runs.
  load_inputs();
  make_outputs();
  if (m_mapping || !m_opt.fg_controls.empty()) {
    m_pilot_writer = std::make_unique<net::Writer<msg::PilotInput>>(m_participant, m_pilot_topic, m_clock);
  }
  if (m_mapping) open_inceptor();
  if (!m_opt.fg_controls.empty()) {
    m_fg_receiver = std::make_unique<net::UdpReceiver>(
        m_io, endpoint_of(m_opt.fg_controls, "--fg-controls"),
        [this](std::span<const std::uint8_t> d, const asio::ip::udp::endpoint&) { on_fg_controls(d); },
        // One byte beyond the packet size: an oversized datagram is seen as such, not truncated to fit.
        cockpit::fg_ctrls::k_size + 1);
    m_status = "inceptor: FlightGear controls stream on " + m_opt.fg_controls + " (waiting for packets)";
  }
  if (!m_pilot_writer) m_status = "no inceptor: image-generator bridge only";
  m_waitset.attach(m_state_reader, 1);
}

CockpitNode::~CockpitNode() {
  m_stopping = true;
  m_waitset.wake();
  if (m_reader_thread.joinable()) m_reader_thread.join();
  if (m_ig_log != nullptr) std::fclose(m_ig_log);
}

void CockpitNode::load_inputs() {
  if (!m_opt.fg_controls.empty() && (!m_opt.mapping.empty() || !m_opt.pilot_script.empty())) {
    throw config::ConfigError("--fg-controls: FlightGear's controls stream is the inceptor; it cannot be combined "
                              "with --mapping or --pilot-script");
  }
  if (!m_opt.mapping.empty()) {
    m_mapping = cockpit::load_mapping(m_opt.mapping);
  } else if (!m_opt.pilot_script.empty()) {
    m_mapping = cockpit::parse_mapping(embedded_virtual_mapping(), "built-in virtual_inceptor.toml");
  }
  if (!m_opt.pilot_script.empty()) {
    m_script = cockpit::PilotScript::load(m_opt.pilot_script);
    if (m_mapping->api != cockpit::DeviceApi::joystick) {
      throw config::ConfigError(m_mapping->origin + ": device.api: --pilot-script drives a virtual joystick; "
                                                    "it needs api = \"joystick\"");
    }
    if (!m_mapping->device_guid.empty()) {
      throw config::ConfigError(m_mapping->origin + ": device.guid: --pilot-script's virtual joystick has its "
                                                    "own GUID; name the device by name only");
    }
  }
  if (m_mapping && m_mapping->ig_delay_ms) m_ig_delay_ms = *m_mapping->ig_delay_ms;
  if (m_opt.ig_delay_ms) m_ig_delay_ms = *m_opt.ig_delay_ms;
}

void CockpitNode::make_outputs() {
  struct Spec {
    IgKind kind;
    std::string destination;
    double rate_hz;
    std::string where;
  };
  std::vector<Spec> specs;
  if (m_mapping) {
    for (const auto& o : m_mapping->outputs) specs.push_back({o.kind, o.destination, o.rate_hz, m_mapping->origin + ": " + o.key});
  }
  for (const auto& d : m_opt.flightgear) specs.push_back({IgKind::flightgear, d, m_opt.ig_rate_hz, "--flightgear"});
  for (const auto& d : m_opt.flightgear_rotor) {
    specs.push_back({IgKind::flightgear_rotor, d, m_opt.ig_rate_hz, "--flightgear-rotor"});
  }
  for (const auto& d : m_opt.xplane) {
    // X-Plane listens on 49000; a bare host means that port.
    std::string dest = d.find(':') == std::string::npos ? d + ":" + std::to_string(cockpit::vehx::k_default_port) : d;
    specs.push_back({IgKind::xplane, dest, m_opt.ig_rate_hz, "--xplane"});
  }
  for (const auto& s : specs) {
    IgOutput out;
    out.kind = s.kind;
    out.rate_hz = s.rate_hz;
    out.label = std::string(cockpit::ig_kind_name(s.kind)) + " " + s.destination;
    out.sender = std::make_unique<net::UdpSender>(m_io, endpoint_of(s.destination, s.where));
    m_outputs.push_back(std::move(out));
  }
  if (!m_opt.ig_log.empty()) {
    m_ig_log = std::fopen(m_opt.ig_log.c_str(), "w");
    if (m_ig_log == nullptr) throw config::ConfigError("--ig-log " + m_opt.ig_log + ": cannot write the file");
    std::fprintf(m_ig_log, "wall_ns,latitude_deg,longitude_deg,altitude_msl_m,roll_deg,pitch_deg,heading_deg,"
                           "rotor_rpm,blade1_deg\n");
  }
}

void CockpitNode::open_inceptor() {
  m_sdl = std::make_unique<SdlJoysticks>();
  m_inceptor = std::make_unique<Inceptor>(*m_mapping);
  if (m_script) {
    int axes = 4, buttons = 8;
    for (const auto& a : m_mapping->axes) axes = std::max(axes, a.index + 1);
    for (const auto& b : m_mapping->buttons) {
      if (b) buttons = std::max(buttons, b->index + 1);
    }
    std::string name = m_opt.pilot_script_device.empty() ? m_mapping->device_name : m_opt.pilot_script_device;
    m_virtual = std::make_unique<VirtualStick>(name, axes, std::min(buttons, 32));
    if (m_script->at(0.0).connected) m_virtual->attach();
  }
  // SDL reports the devices present at start as "added": the same handler
  // opens the mapped one and counts the others.
  for (const auto& ev : m_sdl->update()) handle_hotplug(ev, true);
  if (!m_inceptor->connected()) {
    std::string present;
    for (const auto& d : m_sdl->devices()) present += "\n    \"" + d.name + "\" guid " + d.guid;
    std::string msg = m_mapping->origin + ": " + (m_mapping->device_guid.empty() ? "device.name" : "device.guid") +
                      ": no connected device matches" +
                      (m_mapping->device_name.empty() ? "" : " name \"" + m_mapping->device_name + "\"") +
                      (m_mapping->device_guid.empty() ? "" : " guid " + m_mapping->device_guid) +
                      (present.empty() ? " (no joystick is connected)" : "; connected:" + present);
    if (!m_opt.wait_for_device) {
      throw config::ConfigError(msg + "\n  (--wait-for-device starts without it, inceptor lost until it appears)");
    }
    report(msg + "; waiting for it (PilotInput.inceptor_lost set)");
    m_status = "inceptor LOST: waiting for the device";
  }
}

void CockpitNode::handle_hotplug(const SdlJoysticks::HotPlug& ev, bool at_start) {
  if (!ev.added) {
    if (m_inceptor->connected() && ev.instance == m_inceptor->instance()) {
      m_inceptor->close();
      ++m_device_losses;
      m_status = "inceptor LOST: \"" + m_inceptor->name() + "\" removed";
      report(m_status + "; PilotInput.inceptor_lost set, the flight model holds");
    }
    return;
  }
  auto d = m_sdl->device(ev.device_index);
  if (!d || (m_inceptor->connected() && d->instance == m_inceptor->instance())) return;
  if (!m_inceptor->matches(*d) || m_inceptor->connected()) {
    ++m_unknown_devices;
    report("ignoring device \"" + d->name + "\" (guid " + d->guid + "): " +
           (m_inceptor->connected() ? "the inceptor is already connected" : "the mapping does not name it"));
    return;
  }
  if (auto why = m_inceptor->misfit(*d)) {
    if (at_start) throw config::ConfigError(*why);
    ++m_unknown_devices;
    report("refusing device: " + *why);
    return;
  }
  if (!m_inceptor->open(*d)) {
    report("cannot open \"" + d->name + "\": " + SDL_GetError());
    return;
  }
  if (!at_start) ++m_device_returns;
  m_status = "inceptor: \"" + d->name + "\" connected";
  report(m_status + (at_start ? "" : " again; PilotInput.inceptor_lost cleared"));
}

Sample CockpitNode::sample_sdl() {
  if (m_script) {
    auto row = m_script->at(seconds(m_clock.now() - m_start));
    if (row.connected && !m_virtual->attached()) m_virtual->attach();
    if (!row.connected && m_virtual->attached()) m_virtual->detach();
    std::vector<int> raw(static_cast<std::size_t>(m_virtual->axes()), 0);  // unmapped axes rest at 0
    for (Control c : cockpit::k_controls) {
      const auto& b = m_mapping->axis(c);
      raw[static_cast<std::size_t>(b.index)] = cockpit::raw_from_position(b, c, row.position[static_cast<int>(c)]);
    }
    m_virtual->set(raw, row.buttons);
  }
  for (const auto& ev : m_sdl->update()) handle_hotplug(ev, false);

  Sample s = m_last;
  s.sample_time_ns = m_clock.now().count();
  s.mode = pilcfd_msg_MODE_NONE;
  s.lost = !m_inceptor->connected();
  if (s.lost) {
    m_last_mode_buttons = {};
    return s;
  }
  Inceptor::Raw raw = m_inceptor->read();
  for (Control c : cockpit::k_controls) {
    int i = static_cast<int>(c);
    s.control[i] = cockpit::control_value(m_mapping->axis(c), c, raw.axes[i]);
  }
  s.buttons = raw.buttons;
  // A mode request is sent once, in the sample where its button goes down.
  for (ModeButton b : cockpit::k_mode_buttons) {
    int i = static_cast<int>(b);
    if (raw.mode_buttons[i] && !m_last_mode_buttons[i] && s.mode == pilcfd_msg_MODE_NONE) s.mode = mode_of(b);
    m_last_mode_buttons[i] = raw.mode_buttons[i];
  }
  return s;
}

Sample CockpitNode::sample_fg_controls() {
  Sample s = m_last;
  s.mode = pilcfd_msg_MODE_NONE;
  net::Nanoseconds now = m_clock.now();
  bool lost = !m_fg_last || now - m_fg_last_at > k_fg_stream_timeout;
  if (lost != s.lost) {
    m_status = lost ? "inceptor LOST: no FlightGear controls packet for 0.25 s"
                    : "inceptor: FlightGear controls stream on " + m_opt.fg_controls;
    if (lost) ++m_device_losses;
    if (!lost && m_device_losses > m_device_returns) ++m_device_returns;
    report(m_status);
  }
  s.lost = lost;
  if (lost) return s;
  // FlightGear's sign conventions are the pilot's: aileron right, elevator
  // forward (nose down), rudder right are positive; throttle 0..1 is the
  // collective of its helicopter joystick configurations.
  s.control[static_cast<int>(Control::lateral)] = m_fg_last->aileron;
  s.control[static_cast<int>(Control::longitudinal)] = m_fg_last->elevator;
  s.control[static_cast<int>(Control::pedal)] = m_fg_last->rudder;
  s.control[static_cast<int>(Control::collective)] = m_fg_last->throttle;
  s.sample_time_ns = m_fg_last_at.count();
  bool frozen = (m_fg_last->freeze & cockpit::fg_ctrls::k_freeze_master) != 0;
  bool was = (m_fg_last_freeze & cockpit::fg_ctrls::k_freeze_master) != 0;
  if (frozen != was) s.mode = frozen ? pilcfd_msg_MODE_FREEZE : pilcfd_msg_MODE_FLY;
  m_fg_last_freeze = m_fg_last->freeze;
  return s;
}

void CockpitNode::on_inceptor_tick(net::Nanoseconds due) {
  Sample s = m_sdl ? sample_sdl() : sample_fg_controls();
  msg::PilotInput in{};
  in.cockpit_id = m_opt.cockpit_id;
  in.lateral = static_cast<float>(s.control[static_cast<int>(Control::lateral)]);
  in.longitudinal = static_cast<float>(s.control[static_cast<int>(Control::longitudinal)]);
  in.collective = static_cast<float>(s.control[static_cast<int>(Control::collective)]);
  in.pedal = static_cast<float>(s.control[static_cast<int>(Control::pedal)]);
  in.buttons = s.buttons;
  in.mode_request = s.mode;
  in.inceptor_lost = s.lost;
  // The time the device was read, on the header's clock (CLOCK_MONOTONIC).
  in.inceptor_sample_time_ns = s.sample_time_ns;
  m_pilot_writer->write(in, net::Nanoseconds{m_newest_sim_time_ns});
  m_last = s;
  ++m_samples;

  net::Nanoseconds t{s.sample_time_ns};
  if (m_sdl && m_last_sample_time.count() != 0) {
    double period_s = seconds(t - m_last_sample_time);
    m_max_period_s = std::max(m_max_period_s, period_s);
    m_telemetry.record_step(period_s, seconds(k_sample_period));
  }
  m_last_sample_time = t;
  check_phase(due);
}

// The sim takes the newest PilotInput once a step, around the time it
// publishes the step's state (pilcfd-sim takes it just after publishing,
// before it sleeps to the next step). A sample written just before that
// moment is used at once; one written just after waits a whole step. Both
// loops run at fixed periods on CLOCK_MONOTONIC, so the phase between them
// holds for a run and, left free, lands anywhere: the pilot's latency would
// be 10 to 20 ms by chance. So the 20 ms schedule is moved to sample
// sample_lead_ms before a state is published (the state's source wall
// time), measured over the last 2 s of states; it is moved again only if
// the phase drifts by more than 1 ms (the sim resynchronised after a stall),
// at most every 2 s.
void CockpitNode::check_phase(net::Nanoseconds due) {
  if (m_opt.sample_lead_ms <= 0.0 || m_relocking) return;
  auto phase = m_sim_phase.phase_ns();
  if (!phase) return;
  const std::int64_t period = k_state_period.count();
  const auto lead = std::chrono::duration_cast<net::Nanoseconds>(std::chrono::duration<double, std::milli>(m_opt.sample_lead_ms));
  const std::int64_t want = ((*phase - lead.count()) % period + period) % period;
  const std::int64_t err = cockpit::circular_difference(due.count(), want, period);
  if (std::llabs(err) <= k_phase_tolerance.count()) return;
  net::Nanoseconds now = m_clock.now();
  if (m_last_relock.count() != 0 && now - m_last_relock < k_relock_interval) return;
  // The next time at the wanted phase, at least a millisecond ahead.
  std::int64_t next = now.count() + 1'000'000;
  next += ((want - next) % period + period) % period;
  m_relocking = true;
  asio::post(m_io, [this, next, err] {
    m_inceptor_timer->stop();
    m_relock_timer.expires_after(net::Nanoseconds{next} - m_clock.now());
    m_relock_timer.async_wait([this, err](const boost::system::error_code& e) {
      m_relocking = false;
      if (e || m_stopping) return;
      m_inceptor_timer->start();  // tick 0 now: the schedule continues from here
      m_last_relock = m_clock.now();
      ++m_relocks;
      report("inceptor schedule phase-locked to the flight model's steps (moved " +
             fmt("%.1f", static_cast<double>(-err) * 1e-6) + " ms; samples " +
             fmt("%g", m_opt.sample_lead_ms) + " ms before each state)");
    });
  });
}

void CockpitNode::on_ig_tick(IgOutput& out) {
  auto render_at = m_clock.now() - std::chrono::duration_cast<net::Nanoseconds>(
                                       std::chrono::duration<double, std::milli>(m_ig_delay_ms));
  auto s = m_states.at(render_at.count());
  if (!s) return;  // no state yet
  cockpit::IgFrame f = cockpit::make_frame(s->state);
  switch (out.kind) {
    case IgKind::flightgear: {
      auto p = cockpit::fg_fdm::encode(f);
      out.sender->send(p);
      if (m_ig_log != nullptr) {
        std::fprintf(m_ig_log, "%lld,%.9f,%.9f,%.4f,%.5f,%.5f,%.5f,%.3f,%.3f\n",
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

void CockpitNode::on_fg_controls(std::span<const std::uint8_t> datagram) {
  auto d = cockpit::fg_ctrls::decode(datagram);
  if (!d.value) {
    ++m_rejected_packets;
    // The first few and then every hundredth, so a flood does not flood the log.
    if (m_rejected_packets <= 5 || m_rejected_packets % 100 == 0) {
      report("rejected packet " + std::to_string(m_rejected_packets) + " on --fg-controls: " + d.error);
    }
    return;
  }
  m_fg_last = d.value;
  m_fg_last_at = m_clock.now();
}

void CockpitNode::on_telemetry_tick() {
  m_telemetry.set_rejected(m_rejected_packets + m_state_reader.counters().rejected);
  if (m_inceptor_timer && m_inceptor_timer->missed() > m_missed_reported) {
    m_telemetry.count_deadline_miss(m_inceptor_timer->missed() - m_missed_reported);
    m_missed_reported = m_inceptor_timer->missed();
  }
  m_telemetry.set_counter("pilot_inputs_written", m_pilot_writer ? m_pilot_writer->written() : 0);
  m_telemetry.set_counter("inceptor_connected", m_pilot_writer && !m_last.lost ? 1 : 0);
  m_telemetry.set_counter("inceptor_losses", m_device_losses);
  m_telemetry.set_counter("inceptor_returns", m_device_returns);
  m_telemetry.set_counter("unknown_devices_rejected", m_unknown_devices);
  m_telemetry.set_counter("udp_packets_rejected", m_rejected_packets);
  m_telemetry.set_counter("inceptor_timer_missed_ticks", m_inceptor_timer ? m_inceptor_timer->missed() : 0);
  m_telemetry.set_counter("states_received", m_states_received);
  m_telemetry.set_counter("states_out_of_order", m_states.out_of_order());
  m_telemetry.set_counter("state_clock_mismatches", m_clock_mismatches.load());
  m_telemetry.set_counter("inceptor_phase_relocks", m_relocks);
  m_telemetry.set_counter("ig_frames", m_states.frames());
  m_telemetry.set_counter("ig_frames_held", m_states.held_frames());
  std::uint64_t sent = 0, errors = 0;
  for (const auto& o : m_outputs) {
    sent += o.sender->sent();
    errors += o.sender->errors();
  }
  m_telemetry.set_counter("ig_packets_sent", sent);
  m_telemetry.set_counter("ig_send_errors", errors);
  m_telemetry.set_status(m_status);
  m_telemetry.tick(net::Nanoseconds{m_newest_sim_time_ns});
}

void CockpitNode::read_states() {
  while (!m_stopping) {
    m_waitset.wait(200ms);
    m_state_reader.take([this](const msg::AircraftState& s) {
      cockpit::IgState g = to_ig_state(s);
      auto now = m_clock.now().count();
      if (std::llabs(now - g.time_ns) > k_clock_mismatch.count()) {
        g.time_ns = now;
        ++m_clock_mismatches;
      }
      std::int64_t sim_ns = s.header.sim_time_ns;
      asio::post(m_io, [this, g, sim_ns] {
        m_sim_phase.add(g.time_ns);
        m_states.push(g);
        m_newest_sim_time_ns = sim_ns;
        ++m_states_received;
      });
    });
  }
}

void CockpitNode::report(const std::string& what) { std::cerr << "pilcfd-cockpit: " << what << std::endl; }

void CockpitNode::stop(const char* why) {
  if (m_stopping.exchange(true)) return;
  report(std::string("stopping (") + why + ")");
  if (m_inceptor_timer) m_inceptor_timer->stop();
  if (m_telemetry_timer) m_telemetry_timer->stop();
  for (auto& o : m_outputs) o.timer->stop();
  if (m_fg_receiver) m_fg_receiver->close();
  m_signals.cancel();
  m_duration_timer.cancel();
  m_relock_timer.cancel();
  m_waitset.wake();
  m_io.stop();
}

int CockpitNode::run() {
  m_start = m_clock.now();
  m_reader_thread = std::thread([this] { read_states(); });
  if (m_pilot_writer) {
    m_inceptor_timer = std::make_unique<net::AsioPeriodicTimer>(
        m_io, m_clock, k_sample_period, [this](net::Nanoseconds due) { on_inceptor_tick(due); });
    m_inceptor_timer->start();
  }
  for (auto& o : m_outputs) {
    auto period = std::chrono::duration_cast<net::Nanoseconds>(std::chrono::duration<double>(1.0 / o.rate_hz));
    IgOutput* p = &o;
    o.timer = std::make_unique<net::AsioPeriodicTimer>(m_io, m_clock, period, [this, p](net::Nanoseconds) { on_ig_tick(*p); });
    o.timer->start();
  }
  m_telemetry_timer = std::make_unique<net::AsioPeriodicTimer>(m_io, m_clock, 100ms,
                                                               [this](net::Nanoseconds) { on_telemetry_tick(); });
  m_telemetry_timer->start();
  m_signals.async_wait([this](const boost::system::error_code& err, int sig) {
    if (!err) stop(sig == SIGINT ? "SIGINT" : "SIGTERM");
  });
  if (m_opt.duration_s > 0) {
    m_duration_timer.expires_after(std::chrono::duration_cast<net::Nanoseconds>(std::chrono::duration<double>(m_opt.duration_s)));
    m_duration_timer.async_wait([this](const boost::system::error_code& err) {
      if (!err) stop("--duration-s reached");
    });
  }
  std::string outs;
  for (const auto& o : m_outputs) outs += (outs.empty() ? "" : ", ") + o.label + " at " + fmt("%g", o.rate_hz) + " Hz";
  report(m_status + "; image generators: " + (outs.empty() ? "none" : outs) + "; render delay " +
         fmt("%g", m_ig_delay_ms) + " ms; DDS " + m_participant.config_origin() + " domain " +
         std::to_string(m_participant.domain_id()));
  std::cout << "pilcfd-cockpit: ready" << std::endl;

  m_io.run();

  m_stopping = true;
  m_waitset.wake();
  m_reader_thread.join();
  on_telemetry_tick();
  m_telemetry.publish(net::Nanoseconds{m_newest_sim_time_ns});
  double wall_s = seconds(m_clock.now() - m_start);
  std::string sent;
  for (const auto& o : m_outputs) sent += ", " + o.label + " " + std::to_string(o.sender->sent()) + " packets";
  std::cout << "pilcfd-cockpit: stopped after " << fmt("%.1f", wall_s) << " s: " << m_samples
            << " PilotInput samples (max period " << fmt("%.1f", m_max_period_s * 1e3) << " ms, "
            << (m_inceptor_timer ? m_inceptor_timer->missed() : 0) << " missed ticks), " << m_states_received
            << " states, " << m_relocks << " phase locks, " << m_states.held_frames() << " of " << m_states.frames() << " frames held" << sent
            << ", " << m_rejected_packets << " packets rejected, " << m_device_losses << " inceptor losses, "
            << m_unknown_devices << " unknown devices" << std::endl;
  return 0;
}

}  // namespace

int run_node(const NodeOptions& opt) {
  int rc = 0;
  {
    CockpitNode node(opt);
    rc = node.run();
  }
  // The node's signal set restored the default disposition when it went; a
  // late duplicate SIGINT / SIGTERM (a process group signalled after the
  // process itself) must not turn a clean stop into a kill.
  std::signal(SIGINT, SIG_IGN);
  std::signal(SIGTERM, SIG_IGN);
  return rc;
}

}  // namespace pilcfd::cockpit_app
