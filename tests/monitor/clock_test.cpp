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

// The coupled smoke through the launcher, the CFD side started by a
// --cfd-command that shifts the bridge's clock by -2 s (mpirun -x): every raw
// round trip is then negative (clock-inconsistent), the monitor's estimate
// of the bridge holds -2000 ms within its uncertainty, the corrected round
// trip is close to the receive-time one (which needs no shared clock but
// carries the monitor's own delays), and the lockstep flight is the same as
// with no offset: the offset moves stamps, never the physics.
TEST(MonitorClock, CorrectsTheRoundTripOfAShiftedBridgeAndFliesTheSame) {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  setenv("PILCFD_DDS_DOMAIN", std::to_string(1 + (getpid() + 7) % 200).c_str(), 1);
  const std::string dir = ::testing::TempDir() + "pilcfd_clock_cfd_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string cfd = dir + "/cfd.sh";
  {
    std::ofstream f(cfd);
    f << "#!/bin/sh\nexec mpirun --oversubscribe -x PILCFD_CLOCK_OFFSET_NS=-2000000000 -np 1 " << PILCFD_BRIDGE_EXE
      << " \"$@\" : -np 2 " << PILCFD_SOLVER_EXE << " \"$@\"\n";
  }
  std::filesystem::permissions(cfd, std::filesystem::perms::owner_all);
  const std::string scenario = std::string(PILCFD_SCENARIOS) + "/hover_ige_1R_smoke.toml";
  test::PeerProcess shifted(PILCFD_LAUNCHER_EXE, {"run", scenario, "--out", dir + "/shifted", "--monitor", "--no-plots",
                                                  "--cfd-command", cfd});
  ASSERT_EQ(shifted.wait_exit(120s), 0) << shifted.output();
  test::PeerProcess plain(PILCFD_LAUNCHER_EXE, {"run", scenario, "--out", dir + "/plain", "--no-plots"});
  ASSERT_EQ(plain.wait_exit(120s), 0) << plain.output();

  const auto j = read_json(dir + "/shifted/monitor.json");
  const auto& procs = j["clock_offset_ms"][net::host_name()]["processes"];
  ASSERT_TRUE(procs.contains("pilcfd-cfd-bridge")) << j["clock_offset_ms"].dump(2);
  const auto& bridge = procs["pilcfd-cfd-bridge"];
  EXPECT_LE(std::abs(bridge["offset"].get<double>() + 2000.0), bridge["uncertainty"].get<double>()) << bridge.dump();
  EXPECT_EQ(j["exchange_round_trip_ms"]["count"].get<int>(), 0) << "every raw round trip is negative";
  const auto& corrected = j["exchange_round_trip_corrected_ms"];
  const auto& receive = j["exchange_round_trip_receive_ms"];
  ASSERT_GT(corrected["count"].get<int>(), 50) << corrected.dump();
  EXPECT_EQ(corrected["negative"].get<int>(), 0);
  // The receive-time figure adds the monitor's delays in taking each sample
  // (a few ms on a loaded machine), either way.
  EXPECT_NEAR(corrected["p50"].get<double>(), receive["p50"].get<double>(), corrected["uncertainty"].get<double>() + 5.0)
      << corrected.dump() << receive.dump();
  std::cout << "round trip p50: corrected " << corrected["p50"].get<double>() << " ms (uncertainty p50 "
            << corrected["uncertainty_p50"].get<double>() << ", max " << corrected["uncertainty"].get<double>()
            << " ms), receive-time " << receive["p50"].get<double>() << " ms; bridge offset "
            << bridge["offset"].get<double>() << " ms +- " << bridge["uncertainty"].get<double>() << " ms\n";

  // The same flight: every column but the step's wall time (the last).
  auto without_wall = [](const std::string& path) {
    std::ifstream in(path);
    std::string all, line;
    while (std::getline(in, line)) all += line.substr(0, line.rfind(',')) + "\n";
    return all;
  };
  const std::string a = without_wall(dir + "/shifted/timeseries.csv");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, without_wall(dir + "/plain/timeseries.csv"));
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
