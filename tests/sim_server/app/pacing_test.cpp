// Functional: the pacing of `pilcfd-sim run --pace realtime` measured from
// outside the simulator, as a cockpit or image generator sees it: this test
// process subscribes to AircraftState over DDS and records the receive
// times. The bound is loose on purpose (mean period 10 ms +- 30 % over an
// 8 s free flight): the catch-up of the paced loop keeps the mean on a busy
// 2-core machine even when single periods stretch; the spread of the
// periods is a benchmark figure (bench/sim_pacing.sh), not a test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "child_process.hpp"
#include "pacing_probe.hpp"

using namespace pilcfd;
using namespace std::chrono_literals;

TEST(SimPacing, RealtimeRunPublishesEveryTenMillisecondsSeenFromAnotherProcess) {
  test::use_private_domain();
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / ("pilcfd_pacing_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The hover-hold scenario, shortened to 8 s of free flight, without its checks.
  std::string text;
  {
    std::ifstream in(std::string(PILCFD_SCENARIOS) + "/hover_hold.toml");
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  text.replace(text.find("free_flight_s = 30"), 18, "free_flight_s = 8");
  text.replace(text.find("../data/uh60a"), 13, std::string(PILCFD_SCENARIOS) + "/../data/uh60a");
  text.erase(text.find("[[checks]]"));  // the flight's own checks are not this test's business
  std::ofstream(dir / "pacing.toml") << text;

  net::SteadyClock clock;
  net::Participant p("pilcfd-test-pacing");
  net::Topic<msg::AircraftState> topic(p);
  net::Reader<msg::AircraftState> reader(p, topic);
  test::PeerProcess sim(PILCFD_SIM,
                        {"run", (dir / "pacing.toml").string(), "--pace", "realtime", "--out", (dir / "run").string()});
  ASSERT_TRUE(reader.wait_for_writers(1, 60s)) << "pilcfd-sim did not start publishing";
  const auto samples = test::record_free_flight(reader, clock, 60s, 1500ms);
  const test::PacingStats st = test::pacing_stats(samples);
  EXPECT_EQ(sim.wait_exit(30s), 0) << sim.output();

  ASSERT_GE(st.samples, 400u) << "too few AircraftState samples to judge the pace";
  EXPECT_NEAR(st.mean_period_s, 0.010, 0.003) << "p50 " << st.p50_s << " p95 " << st.p95_s << " max " << st.max_s;
  // Sim time advances at wall-clock speed (the same claim from the headers' sim time).
  EXPECT_NEAR(st.sim_rate, 1.0, 0.3);
  fs::remove_all(dir);
}
