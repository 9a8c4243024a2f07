// Functional, DDS on loopback: pilcfd-sim flies with its clock shifted by
// PILCFD_CLOCK_OFFSET_NS = +1.5 s (every process on one host shares
// CLOCK_MONOTONIC, so the true offset is exactly the injected one), this
// test is the cockpit (un-shifted, with a ClockResponder), and
// pilcfd-monitor probes both. Its estimate of the sim's offset must hold
// 1.5 s within its own uncertainty, the cockpit's 0, and the corrected pilot
// latency must be the raw one (1.5 s too long, the sim's states being
// stamped 1.5 s late) less 1.5 s, within the uncertainty it states.
// Also: a bad PILCFD_CLOCK_OFFSET_NS is refused with status 2 by each program.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "pilcfd/net/clock_probe.hpp"
#include "pilcfd/net/entities.hpp"

using namespace pilcfd;
using namespace std::chrono_literals;

namespace {

constexpr double k_injected_ms = 1500.0;

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(MonitorClock, RecoversAnInjectedOffsetAndCorrectsThePilotLatency) {
  setenv("PILCFD_DDS_DOMAIN", std::to_string(1 + getpid() % 200).c_str(), 1);
  const std::string dir = ::testing::TempDir() + "pilcfd_clock_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string summary = dir + "/monitor.json";
  test::PeerProcess monitor(PILCFD_MONITOR_EXE,
                            {"--quiet", "--json-summary", summary, "--exit-on-end", "--duration-s", "60"});
  test::PeerProcess sim("/usr/bin/env", {"PILCFD_CLOCK_OFFSET_NS=+1500000000", PILCFD_SIM, "run",
                                         std::string(PILCFD_SCENARIOS) + "/piloted_hover.toml", "--pace", "realtime",
                                         "--out", dir + "/run"});
  net::SteadyClock clock(net::Nanoseconds{0});  // this process is not shifted, whatever its environment
  net::Participant p("pilcfd-test-cockpit");
  net::ClockResponder responder(p, clock);
  net::Publication<msg::PilotInput> pilot(p, clock);
  net::Subscription<msg::AircraftState> state(p);
  net::Publication<msg::SimCommand> command(p, clock);
  ASSERT_TRUE(state.wait_for_writers(1, 30s)) << "pilcfd-sim did not start publishing";
  // 1.5 s of states before the first input: the monitor has the estimates
  // of both processes (4 probes a second) before any input is matched.
  std::this_thread::sleep_for(1500ms);
  net::PeriodicLoop loop(clock, 20ms);
  for (int i = 0; i < 250; ++i) {  // 5 s of 50 Hz inputs
    loop.wait_next();
    msg::PilotInput in{};
    in.lateral = 0.1f * static_cast<float>(std::sin(0.05 * i));
    in.collective = 0.5f;
    in.inceptor_sample_time_ns = clock.now().count();
    pilot.write(in, net::Nanoseconds{0});
    state.take([](const msg::AircraftState&) {});
  }
  msg::SimCommand stop{};
  net::set_string(stop.target, "*");
  stop.kind = pilcfd_msg_CMD_STOP;
  net::set_string(stop.argument, "clock test done");
  command.write(stop, net::Nanoseconds{0});
  EXPECT_EQ(sim.wait_exit(30s), 4) << sim.output();
  ASSERT_EQ(monitor.wait_exit(30s), 0) << monitor.output();
  EXPECT_GT(responder.answered(), 10u) << "the monitor probed a few times a second";

  const auto j = read_json(summary);
  const auto& offsets = j["clock_offset_ms"];
  const std::string host = net::host_name();
  ASSERT_TRUE(offsets.contains(host)) << offsets.dump(2);
  const auto& procs = offsets[host]["processes"];
  ASSERT_TRUE(procs.contains("pilcfd-sim")) << offsets.dump(2);
  ASSERT_TRUE(procs.contains("pilcfd-test-cockpit")) << offsets.dump(2);
  const auto& sim_est = procs["pilcfd-sim"];
  const auto& cockpit_est = procs["pilcfd-test-cockpit"];
  EXPECT_LE(std::abs(sim_est["offset"].get<double>() - k_injected_ms), sim_est["uncertainty"].get<double>())
      << sim_est.dump();
  EXPECT_LE(std::abs(cockpit_est["offset"].get<double>()), cockpit_est["uncertainty"].get<double>())
      << cockpit_est.dump();
  // A useful bound on one host: well under the latencies it corrects.
  EXPECT_LT(sim_est["uncertainty"].get<double>(), 5.0);
  EXPECT_GE(sim_est["exchanges"].get<int>(), 10);
  EXPECT_FALSE(offsets[host]["consistent"].get<bool>()) << "one process of the host was shifted alone";
  std::cout << "pilcfd-sim: injected " << k_injected_ms << " ms, estimated " << sim_est["offset"].get<double>()
            << " ms, uncertainty " << sim_est["uncertainty"].get<double>() << " ms (best delay "
            << sim_est["delay"].get<double>() << " ms)\n";

  // Raw: every latency 1.5 s too long. Corrected: back by the estimate.
  const auto& raw = j["pilot_latency_ms"];
  const auto& corrected = j["pilot_latency_corrected_ms"];
  ASSERT_GT(raw["count"].get<int>(), 150) << raw.dump();
  ASSERT_EQ(corrected["count"].get<int>(), raw["count"].get<int>()) << corrected.dump();
  EXPECT_EQ(corrected["uncorrected"].get<int>(), 0);
  EXPECT_EQ(corrected["negative"].get<int>(), 0);
  const double u = corrected["uncertainty"].get<double>();
  for (const char* key : {"p50", "p99", "max"}) {
    const double unshifted = raw[key].get<double>() - k_injected_ms;
    std::cout << "pilot latency " << key << ": raw " << raw[key].get<double>() << " ms, corrected "
              << corrected[key].get<double>() << " ms, raw less the injected offset " << unshifted << " ms (uncertainty "
              << u << " ms)\n";
    EXPECT_LE(std::abs(corrected[key].get<double>() - unshifted), u) << key << ": " << corrected.dump();
    EXPECT_GT(corrected[key].get<double>(), 0.0);
    EXPECT_LT(corrected[key].get<double>(), 100.0);
  }
  std::filesystem::remove_all(dir);
}

TEST(MonitorClock, BadOffsetIsRefusedWithStatus2BeforeAnyWork) {
  const std::string dir = ::testing::TempDir() + "pilcfd_clock_bad_" + std::to_string(getpid());
  for (const char* bad : {"PILCFD_CLOCK_OFFSET_NS=1.5", "PILCFD_CLOCK_OFFSET_NS=99999999999999999",
                          "PILCFD_CLOCK_OFFSET_NS="}) {
    test::PeerProcess monitor("/usr/bin/env", {bad, PILCFD_MONITOR_EXE, "--quiet", "--duration-s", "5"});
    EXPECT_EQ(monitor.wait_exit(10s), 2) << bad;
    test::PeerProcess sim("/usr/bin/env", {bad, PILCFD_SIM, "run", std::string(PILCFD_SCENARIOS) + "/piloted_hover.toml",
                                           "--pace", "realtime", "--out", dir});
    EXPECT_EQ(sim.wait_exit(10s), 2) << bad;
    EXPECT_FALSE(std::filesystem::exists(dir)) << "refused before the run folder was made";
    test::PeerProcess cockpit("/usr/bin/env", {bad, PILCFD_COCKPIT_EXE, "--duration-s", "5"});
    EXPECT_EQ(cockpit.wait_exit(10s), 2) << bad;
  }
}
