// Functional: pilcfd-cockpit as a process, over DDS and UDP on loopback.
// The test process plays the sim (reads PilotInput, writes AircraftState),
// the image generators (UDP receivers decoding what the bridge sends) and
// FlightGear's controls stream; one test runs the real pilcfd-sim.
#include <gtest/gtest.h>
#include <unistd.h>

#include <utility>  // before Asio: C++20 coroutine support in Boost 1.74 needs it
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "ig/fg_native_fdm.hpp"
#include "ig/fg_rotor.hpp"
#include "ig/xplane_vehx.hpp"
#include "inceptor/mapping.hpp"
#include "pilcfd/common/units.hpp"
#include "pilcfd/net/entities.hpp"
#include "pilcfd/net/udp.hpp"
#include "wire_bytes.hpp"

using namespace pilcfd;
using namespace std::chrono_literals;
namespace u = pilcfd::units;

namespace {

std::string temp_dir(const std::string& name) {
  auto d = std::filesystem::path(::testing::TempDir()) / ("pilcfd_cockpit_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

std::string write_file(const std::string& dir, const std::string& name, const std::string& text) {
  std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// The cockpit, stopped by SIGINT after `seconds` (coreutils timeout; its
// --preserve-status gives back the cockpit's own exit status).
// --foreground: without it timeout sends the signal to the child and then
// again to its whole process group, and a second SIGINT that lands after the
// node has restored the default disposition (its teardown) kills it (130).
test::PeerProcess cockpit_for(double seconds, std::vector<std::string> args) {
  std::vector<std::string> a{"--foreground", "--preserve-status", "-s", "INT", std::to_string(seconds), PILCFD_COCKPIT};
  a.insert(a.end(), args.begin(), args.end());
  return test::PeerProcess("/usr/bin/timeout", a);
}

// Collects every sample of a topic while `until` runs.
template <class T>
std::vector<std::pair<net::Nanoseconds, T>> collect(net::Reader<T>& r, const net::Clock& clock,
                                                    net::Nanoseconds duration) {
  std::vector<std::pair<net::Nanoseconds, T>> out;
  auto end = clock.now() + duration;
  while (clock.now() < end) {
    r.wait(20ms);
    r.take([&](const T& s) { out.emplace_back(clock.now(), s); });
  }
  return out;
}

// A UDP receiver on a free loopback port, its datagrams kept with their arrival times.
struct Capture {
  net::SteadyClock clock;
  std::vector<std::pair<net::Nanoseconds, std::vector<std::uint8_t>>> packets;
  net::UdpReceiver rx;
  explicit Capture(boost::asio::io_context& io)
      : rx(io, {boost::asio::ip::make_address_v4("127.0.0.1"), 0},
           [this](std::span<const std::uint8_t> d, const boost::asio::ip::udp::endpoint&) {
             packets.emplace_back(clock.now(), std::vector<std::uint8_t>(d.begin(), d.end()));
           }) {}
  std::string where() const { return "127.0.0.1:" + std::to_string(rx.port()); }
};

// The last Telemetry sample pilcfd-cockpit published within `duration`.
std::optional<msg::Telemetry> last_cockpit_telemetry(net::Reader<msg::Telemetry>& r, const net::Clock& clock,
                                                     net::Nanoseconds duration) {
  std::optional<msg::Telemetry> last;
  for (const auto& [at, t] : collect(r, clock, duration)) {
    if (std::string(t.process) == "pilcfd-cockpit") last = t;
  }
  return last;
}

// A mapping with axes 0..3 and no shaping for the device `name`, plus `extra` TOML.
std::string plain_mapping(const std::string& name, const std::string& extra = "") {
  return "[device]\nname = \"" + name + "\"\n[axes.lateral]\naxis = 0\n[axes.longitudinal]\naxis = 1\n" +
         "[axes.collective]\naxis = 2\n[axes.pedal]\naxis = 3\n" + extra;
}

std::map<std::string, std::uint64_t> counters_of(const msg::Telemetry& t) {
  std::map<std::string, std::uint64_t> m;
  for (std::uint32_t i = 0; i < t.counters._length; ++i) m[t.counters._buffer[i].name] = t.counters._buffer[i].value;
  return m;
}

// Dead band, then expo: the formulas of docs/cockpit.md, written out again
// here so the test does not trust the library's shaping.
double shaped(double x, double dead_band, double expo) {
  double m = std::abs(x);
  double y = m <= dead_band ? 0.0 : std::copysign((m - dead_band) / (1.0 - dead_band), x);
  return (1.0 - expo) * y + expo * y * y * y;
}

const char* k_shaping_mapping = R"(
[device]
name = "pilcfd virtual inceptor"
[axes.lateral]
axis = 0
dead_band = 0.1
expo = 0.5
raw_min = -30000
raw_centre = 1000
raw_max = 31000
[axes.longitudinal]
axis = 1
invert = true
expo = 0.3
[axes.collective]
axis = 2
invert = true
raw_min = -32000
raw_max = 32000
[axes.pedal]
axis = 3
dead_band = 0.05
[buttons]
freeze = 0
)";

}  // namespace

TEST(CockpitNode, VirtualJoystickSamplesArriveMappedShapedEvery20ms) {
  test::use_private_domain();
  std::string dir = temp_dir("shaping");
  std::string mapping = write_file(dir, "stick.toml", k_shaping_mapping);
  // Three held segments; every axis steps at once (two rows at one time).
  std::string script = write_file(dir, "fly.csv",
                                  "time_s,lateral,longitudinal,collective,pedal,buttons\n"
                                  "0,0,0,0.2,0,0\n"
                                  "2,0,0,0.2,0,0\n"
                                  "2,0.55,0.5,0.75,-0.04,1\n"
                                  "3.5,0.55,0.5,0.75,-0.04,1\n"
                                  "3.5,-1,-0.8,1,0.6,0\n");
  net::SteadyClock clock;
  net::Participant p("pilcfd-test-sim");
  // The history profile (64 samples, 1.28 s of PilotInput): this reader sees
  // every sample written, not only the newest.
  net::Subscription<msg::PilotInput> reader(p, net::QosProfile::StateHistory);
  auto cockpit = cockpit_for(5.0, {"--mapping", mapping, "--pilot-script", script});
  ASSERT_TRUE(cockpit.wait_for_line("pilcfd-cockpit: ready", 30s)) << cockpit.output();
  ASSERT_TRUE(reader.wait_for_writers(1, 10s));
  auto samples = collect(reader, clock, 4500ms);
  EXPECT_EQ(cockpit.wait_exit(10s), 0) << "SIGINT is a clean exit\n" << cockpit.output();

  struct Expect {
    double lateral, longitudinal, collective, pedal;
    std::uint32_t buttons;
  };
  // Stick positions through the shaping: lateral dead band 0.1 + expo 0.5,
  // longitudinal expo 0.3 (its inversion and the collective's are undone by
  // the raw path: the script gives what the hand does), pedal dead band 0.05.
  const Expect segs[] = {
      {0.0, 0.0, 0.2, 0.0, 0},
      {shaped(0.55, 0.1, 0.5), shaped(0.5, 0, 0.3), 0.75, 0.0, 1},
      {shaped(-1, 0.1, 0.5), shaped(-0.8, 0, 0.3), 1.0, shaped(0.6, 0.05, 0), 0},
  };
  ASSERT_NEAR(segs[1].lateral, 0.3125, 1e-12);  // (0.55 - 0.1) / 0.9 = 0.5; 0.5 * 0.5 + 0.5 * 0.125
  int count[3] = {0, 0, 0};
  int freeze_requests = 0;
  // One raw unit is 1/30000 of half travel; through the slopes of the shaping, under 1e-4.
  const double tol = 2e-4;
  for (const auto& [at, s] : samples) {
    EXPECT_FALSE(s.inceptor_lost);
    int seg = s.collective < 0.5 ? 0 : (s.collective < 0.9 ? 1 : 2);
    ++count[seg];
    EXPECT_NEAR(s.lateral, segs[seg].lateral, tol) << "segment " << seg;
    EXPECT_NEAR(s.longitudinal, segs[seg].longitudinal, tol) << "segment " << seg;
    EXPECT_NEAR(s.collective, segs[seg].collective, tol) << "segment " << seg;
    EXPECT_NEAR(s.pedal, segs[seg].pedal, tol) << "segment " << seg;
    EXPECT_EQ(s.buttons, segs[seg].buttons) << "segment " << seg;
    if (s.mode_request == pilcfd_msg_MODE_FREEZE) ++freeze_requests;
  }
  EXPECT_GE(count[0], 20);
  EXPECT_GE(count[1], 50);
  EXPECT_GE(count[2], 30);
  EXPECT_EQ(freeze_requests, 1) << "a mode request goes out once, on the press";

  // Period over the last 100 samples written, by the inceptor sample times
  // and by arrival here. The history reader loses nothing short of a 1.28 s
  // stall, so every sample written is received.
  ASSERT_GE(samples.size(), 101u);
  std::size_t b = samples.size() - 1, a = b - 100;
  auto written = static_cast<double>(samples[b].second.header.sequence_number - samples[a].second.header.sequence_number);
  EXPECT_EQ(written, 100.0) << "every sample written is received";
  double by_sample_ms =
      static_cast<double>(samples[b].second.inceptor_sample_time_ns - samples[a].second.inceptor_sample_time_ns) /
      written / 1e6;
  double by_arrival_ms = std::chrono::duration<double, std::milli>(samples[b].first - samples[a].first).count() / written;
  // The ticks are on absolute 20 ms deadlines: the mean period over 100 of
  // them is off 20 ms only by the difference of the two end samples'
  // wake-up lateness / 100, and by 20 ms / 100 for each tick skipped (a
  // wake-up 40 ms late). +-1 ms allows 100 ms of those in the 2 s on the
  // shared 2-core CI machine; by arrival, the test's own wake-ups add as
  // much again: +-2 ms.
  EXPECT_NEAR(by_sample_ms, 20.0, 1.0);
  EXPECT_NEAR(by_arrival_ms, 20.0, 2.0);
  // The sample time is on the header's clock, shortly before the write.
  for (const auto& [at, s] : samples) {
    EXPECT_LE(s.inceptor_sample_time_ns, s.header.source_wall_time_ns);
    EXPECT_LT(s.header.source_wall_time_ns - s.inceptor_sample_time_ns, 20'000'000);
  }
}

TEST(CockpitNode, DeviceLossSetsTheFlagAndTheSimHolds) {
  test::use_private_domain();
  std::string dir = temp_dir("loss");
  // Centred, collective in the detent; the device is gone from 3 s to 5 s.
  std::string script = write_file(dir, "loss.csv",
                                  "time_s,lateral,longitudinal,collective,pedal,connected\n"
                                  "0,0,0,0.5,0,1\n"
                                  "3,0,0,0.5,0,0\n"
                                  "5,0,0,0.5,0,1\n");
  test::PeerProcess sim(PILCFD_SIM, {"run", std::string(PILCFD_SCENARIOS) + "/piloted_hover.toml", "--pace",
                                     "realtime", "--out", dir + "/run"});
  net::SteadyClock clock;
  net::Participant p("pilcfd-test-monitor");
  net::Topic<msg::PilotInput> pilot_topic(p);
  net::Topic<msg::AircraftState> state_topic(p);
  net::Topic<msg::SimCommand> command_topic(p);
  net::Reader<msg::PilotInput> pilot(p, pilot_topic);
  net::Reader<msg::AircraftState> state(p, state_topic);
  net::Writer<msg::SimCommand> command(p, command_topic, clock);
  ASSERT_TRUE(state.wait_for_writers(1, 60s)) << "pilcfd-sim did not start publishing";

  auto cockpit = cockpit_for(9.0, {"--pilot-script", script});
  ASSERT_TRUE(cockpit.wait_for_line("pilcfd-cockpit: ready", 30s)) << cockpit.output();
  ASSERT_TRUE(pilot.wait_for_writers(1, 10s));
  // Flag transitions of the inceptor (by arrival here) and of the sim's hold.
  std::optional<net::Nanoseconds> live_at, lost_at, back_at, hold_at, released_at;
  std::vector<std::pair<net::Nanoseconds, bool>> holds;
  bool lost = true;
  std::uint64_t sequence_after = 0;
  auto end = clock.now() + 8s;
  while (clock.now() < end) {
    pilot.wait(10ms);
    pilot.take([&](const msg::PilotInput& s) {
      if (!s.inceptor_lost && !live_at) live_at = clock.now();
      if (s.inceptor_lost && !lost && !lost_at) lost_at = clock.now();
      if (!s.inceptor_lost && lost && lost_at && !back_at) back_at = clock.now();
      lost = s.inceptor_lost;
    });
    state.take([&](const msg::AircraftState& s) {
      holds.emplace_back(clock.now(), s.inceptor_hold);
      if (lost_at && s.inceptor_hold && !hold_at) hold_at = clock.now();
      if (back_at && hold_at && !s.inceptor_hold && !released_at) released_at = clock.now();
      if (released_at) sequence_after = s.pilot_input_sequence;
    });
  }
  ASSERT_TRUE(live_at) << "no PilotInput from a connected stick\n" << cockpit.output();
  ASSERT_TRUE(lost_at) << "PilotInput.inceptor_lost never set\n" << cockpit.output();
  ASSERT_TRUE(back_at) << "the device was not picked up again";
  ASSERT_TRUE(hold_at) << "AircraftState.inceptor_hold never set";
  ASSERT_TRUE(released_at) << "the hold did not end when the device came back";
  // Before the cockpit streams the sim holds (no input yet); once it does, no hold until the loss.
  for (const auto& [at, hold] : holds) {
    if (at > *live_at + 300ms && at < *lost_at) {
      EXPECT_FALSE(hold) << "no hold while the stick is connected";
    }
  }
  // The flag is the cause: the sim holds within a few of its steps, not
  // after its 0.25 s stream timeout.
  EXPECT_LT(*hold_at - *lost_at, 150ms);
  EXPECT_NEAR(std::chrono::duration<double>(*back_at - *lost_at).count(), 2.0, 0.3);
  EXPECT_LT(*released_at - *back_at, 150ms);
  EXPECT_GT(sequence_after, 0u) << "the states reflect the pilot's input again";
  EXPECT_EQ(cockpit.wait_exit(10s), 0) << cockpit.output();

  msg::SimCommand stop{};
  net::set_string(stop.target, "*");
  stop.kind = pilcfd_msg_CMD_STOP;
  net::set_string(stop.argument, "test done");
  command.write(stop, net::Nanoseconds{0});
  EXPECT_EQ(sim.wait_exit(20s), 4);
}

TEST(CockpitNode, ImageGeneratorStreamsDecodeAndInterpolateOverLoopback) {
  test::use_private_domain();
  boost::asio::io_context io;
  Capture fg(io), rotor(io), xp(io);
  net::SteadyClock clock;
  net::Participant p("pilcfd-test-sim");
  net::Topic<msg::AircraftState> topic(p);
  net::Writer<msg::AircraftState> writer(p, topic, clock);
  auto cockpit = cockpit_for(6.0, {"--flightgear", fg.where(), "--flightgear-rotor", rotor.where(), "--xplane",
                                   xp.where(), "--ig-rate-hz", "50"});
  ASSERT_TRUE(cockpit.wait_for_line("pilcfd-cockpit: ready", 30s)) << cockpit.output();
  ASSERT_TRUE(writer.wait_for_readers(1, 10s));
  // The receivers run on their own thread, so each packet's arrival time is
  // when it came (the loop below sleeps between states).
  auto work = boost::asio::make_work_guard(io);
  std::thread receiving([&] { io.run(); });

  // A climbing, rolling flight at 100 Hz: latitude, longitude and altitude
  // linear in time, roll angle 0.1 rad/s about the body x axis, heading 30 deg.
  // Each state's header carries the wall time of its 10 ms slot, t0 + 10 k ms
  // (as the sim stamps a step), so the bridge's time base is exact whenever
  // this loop writes: a state written late only arrives late.
  const double lat0 = 37.0, dlat = 1e-5, lon0 = -122.0, dlon = 2e-5, alt0 = 100.0, dalt = 2.0, roll_rate = 0.1;
  const double heading = u::deg_to_rad(30.0), omega = 27.0;
  net::PeriodicLoop loop(clock, 10ms);
  const auto t0 = clock.now();
  int k = 0;
  for (; k < 300; ++k) {
    loop.wait_next();
    double t = k * 0.01;
    msg::AircraftState s{};
    s.aircraft_id = 1;
    s.latitude_deg = lat0 + dlat * t;
    s.longitude_deg = lon0 + dlon * t;
    s.altitude_msl_m = alt0 + dalt * t;
    s.height_agl_m = s.altitude_msl_m;
    double r = roll_rate * t;
    // Body to NED: yaw (heading) then roll; w, x, y, z.
    s.quaternion_body_to_ned[0] = std::cos(heading / 2) * std::cos(r / 2);
    s.quaternion_body_to_ned[1] = std::cos(heading / 2) * std::sin(r / 2);
    s.quaternion_body_to_ned[2] = std::sin(heading / 2) * std::sin(r / 2);
    s.quaternion_body_to_ned[3] = std::sin(heading / 2) * std::cos(r / 2);
    s.euler_rad[0] = r;
    s.euler_rad[2] = heading;
    s.body_rates_radps[0] = roll_rate;
    s.rotor_speed_radps = omega;
    s.phase = pilcfd_msg_PHASE_FREE_FLIGHT;
    const std::int64_t slot_ns = static_cast<std::int64_t>(k) * 10'000'000;
    s.header = msg::Header{static_cast<std::uint64_t>(k + 1), slot_ns, t0.count() + slot_ns, p.source_id()};
    writer.forward(s);
  }
  const double t_last = (k - 1) * 0.01;
  const auto stop_at = clock.now();
  std::this_thread::sleep_for(500ms);  // the stream has stopped: the bridge holds the last state
  work.reset();
  io.stop();
  receiving.join();
  EXPECT_EQ(cockpit.wait_exit(10s), 0) << cockpit.output();

  // FlightGear: every packet decodes and lies on the flight at one time t*;
  // it arrives the render delay (20 ms) and a little after t0 + t*.
  ASSERT_GT(fg.packets.size(), 100u);
  int held = 0;
  for (const auto& [at, bytes] : fg.packets) {
    auto d = cockpit::fg_fdm::decode(bytes);
    ASSERT_TRUE(d.value) << d.error;
    double ts = (u::rad_to_deg(d.value->latitude_rad) - lat0) / dlat;
    EXPECT_NEAR(u::rad_to_deg(d.value->longitude_rad), lon0 + dlon * ts, 1e-9);
    EXPECT_NEAR(d.value->altitude_m, alt0 + dalt * ts, 1e-4);
    EXPECT_NEAR(d.value->phi_rad, roll_rate * ts, 2e-6) << "slerp of a single-axis roll is linear in time";
    EXPECT_NEAR(d.value->psi_rad, heading, 2e-6);
    EXPECT_NEAR(d.value->phidot_radps, roll_rate, 1e-6);
    if (at > stop_at + 100ms) {
      EXPECT_NEAR(ts, t_last, 1e-6) << "after the stream stops the newest state is held, not extrapolated";
      ++held;
    } else if (at < stop_at && at > t0 + 60ms) {  // (the first frames clamp to the first state)
      // The bridge renders its clock minus 20 ms on the states' header times,
      // so the frame shows the flight at t0 + ts = the send time - 20 ms: the
      // lag to its arrival here is 20 ms plus the send and the receive
      // (microseconds on loopback), never less. More is wake-up delays on
      // the shared 2-core CI machine: a state reaches the bridge through
      // three threads (Cyclone's receive thread, the node's reader thread,
      // its io_context; one more than 10 ms late makes the bridge hold the
      // newest state it has), a frame reaches this test through one. 30 ms
      // allows each of them a scheduler period or so (CFS's is 12 ms on 2 CPUs).
      double lag_ms = std::chrono::duration<double, std::milli>(at - t0).count() - ts * 1e3;
      EXPECT_GE(lag_ms, 19.99);
      EXPECT_LT(lag_ms, 50.0);
    }
  }
  EXPECT_GE(held, 10);
  // Rate over the 3.5 s of packets: 50 Hz on absolute deadlines, off only by
  // the end packets' wake-up delays (20 ms each: 1.2 % together) and 0.6 %
  // per tick skipped (a wake-up 40 ms late); 5 % allows several of those.
  double stream_s = std::chrono::duration<double>(fg.packets.back().first - fg.packets.front().first).count();
  EXPECT_NEAR(static_cast<double>(fg.packets.size() - 1) / stream_s, 50.0, 2.5);

  ASSERT_GT(xp.packets.size(), 100u);
  for (const auto& [at, bytes] : xp.packets) {
    auto d = cockpit::vehx::decode(bytes);
    ASSERT_TRUE(d.value) << d.error;
    double ts = (d.value->latitude_deg - lat0) / dlat;
    EXPECT_NEAR(d.value->elevation_m, alt0 + dalt * ts, 1e-4);
    EXPECT_NEAR(d.value->roll_deg, u::rad_to_deg(roll_rate * ts), 1e-3);
    EXPECT_NEAR(d.value->heading_deg, 30.0, 1e-3);
  }

  // Rotor: 27 rad/s = 257.831 rpm; the blade turns 27 rad per second of sim time.
  ASSERT_GT(rotor.packets.size(), 100u);
  std::vector<double> az;
  for (const auto& [at, bytes] : rotor.packets) {
    if (at > stop_at) break;
    auto d = cockpit::fg_rotor::decode(bytes);
    ASSERT_TRUE(d.value) << d.error;
    EXPECT_NEAR(d.value->rpm, omega * 60 / (2 * u::pi), 1e-3);
    EXPECT_NEAR(std::fmod(d.value->blade_deg[1] - d.value->blade_deg[0] + 360.0, 360.0), 90.0, 2e-3);
    az.push_back(d.value->blade_deg[0]);
  }
  // Unwrapped azimuth over the packets vs the frames' spacing in time (50 Hz):
  // about 27 * 0.02 rad = 30.9 deg a frame on average.
  double total = 0.0;
  for (std::size_t i = 1; i < az.size(); ++i) total += std::fmod(az[i] - az[i - 1] + 360.0, 360.0);
  EXPECT_NEAR(total / static_cast<double>(az.size() - 1), u::rad_to_deg(omega * 0.02), 3.0);
}

TEST(CockpitNode, FlightGearControlsStreamIsTheInceptorAndBadPacketsAreCounted) {
  test::use_private_domain();
  boost::asio::io_context io;
  // A free port for the cockpit to listen on.
  std::uint16_t port = 0;
  {
    net::UdpReceiver probe(io, {boost::asio::ip::make_address_v4("127.0.0.1"), 0}, [](auto, auto&) {});
    port = probe.port();
  }
  std::string listen = "127.0.0.1:" + std::to_string(port);
  net::SteadyClock clock;
  net::Participant p("pilcfd-test-sim");
  net::Topic<msg::PilotInput> pilot_topic(p);
  net::Topic<msg::Telemetry> telemetry_topic(p);
  net::Reader<msg::PilotInput> pilot(p, pilot_topic);
  net::Reader<msg::Telemetry> telemetry(p, telemetry_topic);
  auto cockpit = cockpit_for(6.0, {"--fg-controls", listen});
  ASSERT_TRUE(cockpit.wait_for_line("pilcfd-cockpit: ready", 30s)) << cockpit.output();
  ASSERT_TRUE(pilot.wait_for_writers(1, 10s));
  net::UdpSender fg(io, net::parse_udp_endpoint(listen));

  auto good = cockpit::test::fg_ctrls_packet();
  auto v26 = good;
  v26[3] = 26;
  auto wild = good;
  cockpit::test::put(wild, 16, {0x40, 0x00, 0, 0, 0, 0, 0, 0});  // elevator 2.0
  std::vector<std::vector<std::uint8_t>> bad = {
      std::vector<std::uint8_t>(good.begin(), good.begin() + 100),  // truncated
      std::vector<std::uint8_t>(good.begin(), good.end() - 1),      // one byte short
      {},                                                           // empty
      std::vector<std::uint8_t>(2000, 0x55),                        // oversized
      v26,                                                          // wrong version
      wild,                                                         // out of range
  };
  net::PeriodicLoop loop(clock, 20ms);
  std::vector<msg::PilotInput> streaming;
  for (int i = 0; i < 100; ++i) {
    loop.wait_next();
    fg.send(good);
    if (i % 10 == 5 && static_cast<std::size_t>(i / 10) < bad.size()) fg.send(bad[static_cast<std::size_t>(i / 10)]);
    pilot.take([&](const msg::PilotInput& s) { streaming.push_back(s); });
  }
  // The stream stops: within the 0.25 s timeout the inceptor is lost.
  auto silent = collect(pilot, clock, 700ms);
  auto last_telemetry = last_cockpit_telemetry(telemetry, clock, 1200ms);
  EXPECT_EQ(cockpit.wait_exit(10s), 0) << cockpit.output();

  int live = 0;
  for (const auto& s : streaming) {
    if (s.inceptor_lost) continue;  // before the first packet
    ++live;
    EXPECT_EQ(s.lateral, 0.5f);
    EXPECT_EQ(s.longitudinal, -0.25f);
    EXPECT_EQ(s.pedal, 0.125f);
    EXPECT_EQ(s.collective, 0.75f);
  }
  EXPECT_GE(live, 50);
  ASSERT_FALSE(silent.empty());
  EXPECT_TRUE(silent.back().second.inceptor_lost) << "no packets for 0.7 s: the inceptor is lost";
  ASSERT_TRUE(last_telemetry) << "no Telemetry from pilcfd-cockpit";
  auto c = counters_of(*last_telemetry);
  EXPECT_EQ(c["udp_packets_rejected"], bad.size());
  EXPECT_EQ(last_telemetry->rejected_samples, bad.size());
  EXPECT_EQ(c["inceptor_losses"], 1u);
  // The stop line gives the stream's own figures (issue 17: it printed an SDL
  // read period of 0.0 ms that was never measured): 100 packets 20 ms apart.
  const std::string stop = cockpit.line_starting("pilcfd-cockpit: stopped");
  EXPECT_NE(stop.find("FlightGear controls: 100 packets received (mean period "), std::string::npos) << stop;
  EXPECT_NE(stop.find(" 6 rejected"), std::string::npos) << stop;
  EXPECT_EQ(stop.find("max period"), std::string::npos) << "no SDL device was read: " << stop;
  EXPECT_EQ(stop.find("unknown devices"), std::string::npos) << "no SDL device was looked for: " << stop;
  const auto at = stop.find("mean period ");
  ASSERT_NE(at, std::string::npos) << stop;
  EXPECT_NEAR(std::stod(stop.substr(at + 12)), 20.0, 2.0) << stop;
}

TEST(CockpitNode, UnknownDeviceIsRefusedOrWaitedForAndCounted) {
  test::use_private_domain();
  std::string dir = temp_dir("unknown");
  std::string mapping = write_file(dir, "stick.toml", plain_mapping("No Such Stick"));
  std::string script = write_file(dir, "s.csv", "time_s,lateral,longitudinal,collective,pedal\n0,0,0,0.5,0\n");
  // The only device present is a virtual joystick of another name: refused
  // before anything runs, naming the file and the key.
  test::PeerProcess refused("/bin/sh", {"-c", std::string(PILCFD_COCKPIT) + " --mapping " + mapping +
                                                  " --pilot-script " + script +
                                                  " --pilot-script-device 'Other Stick' 2>&1"});
  EXPECT_EQ(refused.wait_exit(30s), 2);
  std::string why = refused.output();
  EXPECT_NE(why.find(mapping + ": device.name: no connected device matches name \"No Such Stick\""),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("\"Other Stick\""), std::string::npos) << "lists what is connected: " << why;

  // With --wait-for-device it runs, inceptor lost, the other device counted.
  net::SteadyClock clock;
  net::Participant p("pilcfd-test-sim");
  net::Topic<msg::PilotInput> pilot_topic(p);
  net::Topic<msg::Telemetry> telemetry_topic(p);
  net::Reader<msg::PilotInput> pilot(p, pilot_topic);
  net::Reader<msg::Telemetry> telemetry(p, telemetry_topic);
  auto waiting = cockpit_for(4.0, {"--mapping", mapping, "--pilot-script", script, "--pilot-script-device",
                                   "Other Stick", "--wait-for-device"});
  ASSERT_TRUE(waiting.wait_for_line("pilcfd-cockpit: ready", 30s)) << waiting.output();
  ASSERT_TRUE(pilot.wait_for_writers(1, 10s));
  auto samples = collect(pilot, clock, 1500ms);
  auto last = last_cockpit_telemetry(telemetry, clock, 1000ms);
  EXPECT_EQ(waiting.wait_exit(10s), 0);
  ASSERT_GT(samples.size(), 30u);
  for (const auto& [at, s] : samples) {
    EXPECT_TRUE(s.inceptor_lost);
  }
  ASSERT_TRUE(last);
  EXPECT_EQ(counters_of(*last)["unknown_devices_rejected"], 1u);
  EXPECT_EQ(counters_of(*last)["inceptor_connected"], 0u);

  // A mapping naming a button the device does not have: file and key named.
  std::string big = write_file(dir, "big.toml", plain_mapping("pilcfd virtual inceptor", "[buttons]\nreset = 40\n"));
  test::PeerProcess misfit("/bin/sh", {"-c", std::string(PILCFD_COCKPIT) + " --mapping " + big +
                                                 " --pilot-script " + script + " 2>&1"});
  EXPECT_EQ(misfit.wait_exit(30s), 2);
  EXPECT_NE(misfit.output().find(big + ": buttons.reset: button 40 does not exist"), std::string::npos)
      << misfit.output();
}

TEST(CockpitCalibrate, ScriptedSessionWritesTheMappingFile) {
  std::string dir = temp_dir("calibrate");
  std::string out = dir + "/calibrated.toml";
  std::string input = write_file(dir, "keys.txt", "\n");  // Enter at the rest step; nothing else typed
  test::PeerProcess cal("/bin/sh", {"-c", std::string(PILCFD_COCKPIT) + " calibrate --out " + out +
                                              " --virtual-script " + PILCFD_TEST_DATA +
                                              "/calibration_script.csv --step-timeout-s 20 < " + input});
  ASSERT_EQ(cal.wait_exit(120s), 0) << cal.output();
  std::string log = cal.output();
  EXPECT_NE(log.find("LATERAL cyclic: move it to full LEFT"), std::string::npos) << log;
  EXPECT_NE(log.find("Wrote " + out), std::string::npos) << log;

  cockpit::Mapping m = cockpit::load_mapping(out);
  EXPECT_EQ(m.device_name, "pilcfd calibration script");
  using cockpit::Control;
  struct Want {
    Control c;
    int axis;
    bool invert;
    int min, centre, max;
  };
  for (const Want& w : {Want{Control::lateral, 1, false, -32768, -300, 32767},
                        Want{Control::longitudinal, 3, true, -32768, 200, 32767},
                        Want{Control::pedal, 0, true, -32768, 500, 32767}}) {
    const auto& b = m.axis(w.c);
    EXPECT_EQ(b.index, w.axis) << cockpit::control_name(w.c);
    EXPECT_EQ(b.invert, w.invert) << cockpit::control_name(w.c);
    EXPECT_EQ(b.raw_min, w.min) << cockpit::control_name(w.c);
    EXPECT_EQ(b.raw_centre, w.centre) << cockpit::control_name(w.c);
    EXPECT_EQ(b.raw_max, w.max) << cockpit::control_name(w.c);
  }
  EXPECT_EQ(m.axis(Control::collective).index, 2);
  EXPECT_FALSE(m.axis(Control::collective).invert);
  EXPECT_EQ(m.axis(Control::collective).raw_min, -32000);
  EXPECT_EQ(m.axis(Control::collective).raw_max, 32000);
  using cockpit::ModeButton;
  EXPECT_EQ(m.buttons[static_cast<int>(ModeButton::freeze)]->index, 3);
  EXPECT_EQ(m.buttons[static_cast<int>(ModeButton::fly)]->index, 4);
  EXPECT_EQ(m.buttons[static_cast<int>(ModeButton::trim)]->index, 0);
  EXPECT_EQ(m.buttons[static_cast<int>(ModeButton::reset)]->index, 1);

  // A second run does not overwrite the file without --force.
  test::PeerProcess again("/bin/sh", {"-c", std::string(PILCFD_COCKPIT) + " calibrate --out " + out +
                                                " --virtual-script " + PILCFD_TEST_DATA +
                                                "/calibration_script.csv 2>&1 < " + input});
  EXPECT_EQ(again.wait_exit(30s), 2);
  EXPECT_NE(again.output().find(out + ": exists; give --force"), std::string::npos) << again.output();
}

// Issue 17: every number of the cockpit and its tools finite and in its
// range, an unknown flag refused, all with exit status 2 at once
// (--duration-s nan ran forever; --ig-rate-hz nan, --ig-delay-ms nan were taken).
TEST(CockpitCommandLine, NonFiniteNumbersAndUnknownFlagsExit2) {
  test::use_private_domain();
  const std::string poses = std::string(PILCFD_REPO_DIR) + "/deploy/flightgear/poses.csv";
  struct Case {
    std::string exe;
    std::vector<std::string> args;
  };
  const std::vector<Case> cases = {
      {PILCFD_COCKPIT, {"--duration-s", "nan"}},
      {PILCFD_COCKPIT, {"--duration-s", "inf"}},
      {PILCFD_COCKPIT, {"--ig-rate-hz", "nan", "--duration-s", "1"}},
      {PILCFD_COCKPIT, {"--ig-delay-ms", "nan", "--duration-s", "1"}},
      {PILCFD_COCKPIT, {"--sample-lead-ms", "nan", "--duration-s", "1"}},
      {PILCFD_COCKPIT, {"--cockpit-id", "1e12", "--duration-s", "1"}},
      {PILCFD_COCKPIT, {"--bogus"}},
      {PILCFD_COCKPIT, {"calibrate", "--out", "x.toml", "--step-timeout-s", "nan"}},
      {PILCFD_COCKPIT, {"calibrate", "--out", "x.toml", "--device", "-1"}},
      {PILCFD_COCKPIT, {"calibrate", "--bogus"}},
      {PILCFD_PILOT_LATENCY, {"--duration-s", "nan"}},
      {PILCFD_PILOT_LATENCY, {"--nominal-period-ms", "nan", "--duration-s", "1"}},
      {PILCFD_PILOT_LATENCY, {"--bogus"}},
      {PILCFD_STATE_REPLAY, {poses, "--hold-s", "nan"}},
      {PILCFD_STATE_REPLAY, {poses, "--bogus"}},
  };
  for (const auto& c : cases) {
    std::string line = std::filesystem::path(c.exe).filename().string();
    for (const auto& a : c.args) line += " " + a;
    auto p = test::with_messages(c.exe, c.args);
    EXPECT_EQ(p.wait_exit(10s), 2) << line << ": " << p.output();
  }
  auto p = test::with_messages(PILCFD_COCKPIT, {"--ig-delay-ms", "nan"});
  EXPECT_EQ(p.wait_exit(10s), 2);
  EXPECT_NE(p.output().find("--ig-delay-ms"), std::string::npos) << "names the option: " << p.output();
}

// Issue 17: a --fg-controls port already taken is refused naming the flag and
// the address (Asio's "bind: Address already in use" named neither), exit 2.
TEST(CockpitNode, FgControlsPortInUseNamesTheFlag) {
  test::use_private_domain();
  boost::asio::io_context io;
  net::UdpReceiver taken(io, {boost::asio::ip::make_address_v4("127.0.0.1"), 0}, [](auto, auto&) {});
  const std::string listen = "127.0.0.1:" + std::to_string(taken.port());
  auto p = test::with_messages(PILCFD_COCKPIT, {"--fg-controls", listen, "--duration-s", "5"});
  EXPECT_EQ(p.wait_exit(20s), 2) << p.output();
  EXPECT_NE(p.output().find("--fg-controls " + listen + ": cannot listen: Address already in use"),
            std::string::npos)
      << p.output();
}
