// Functional: pilcfd-sim as a DDS node in a piloted run. This test is the
// cockpit: it publishes a scripted PilotInput stream at 50 Hz (centred, then
// a lateral stick step), reads AircraftState, sees the commanded roll
// attitude reached per the ACAH response, then stops the stream and sees the
// controller hold (inceptor_hold set, attitude back to level, height held)
// and summary.json's `faults` record it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "child_process.hpp"
#include "pilcfd/net/entities.hpp"

using namespace pilcfd;
using namespace std::chrono_literals;

TEST(PilotedNode, StickStepGivesRollAttitudeAndLossOfStreamGivesHold) {
  setenv("PILCFD_DDS_DOMAIN", std::to_string(1 + getpid() % 200).c_str(), 1);
  std::string out_dir = ::testing::TempDir() + "pilcfd_piloted_" + std::to_string(getpid());
  test::PeerProcess sim(PILCFD_SIM, {"run", std::string(PILCFD_SCENARIOS) + "/piloted_hover.toml", "--pace",
                                     "realtime", "--out", out_dir});
  net::SteadyClock clock;
  net::Participant p("pilcfd-test-cockpit");
  net::Topic<msg::PilotInput> pilot_topic(p);
  net::Topic<msg::AircraftState> state_topic(p);
  net::Topic<msg::SimCommand> command_topic(p);
  net::Writer<msg::PilotInput> pilot(p, pilot_topic, clock);
  net::Reader<msg::AircraftState> state(p, state_topic);
  net::Writer<msg::SimCommand> command(p, command_topic, clock);
  ASSERT_TRUE(state.wait_for_writers(1, 30s)) << "pilcfd-sim did not start publishing";

  std::optional<msg::AircraftState> last;
  auto drain = [&] {
    state.take([&](const msg::AircraftState& s) { last = s; });
  };
  // Flies `seconds` with the stick at `lateral` (or no stream when nullopt).
  auto fly = [&](std::optional<float> lateral, double seconds) {
    auto until = clock.now() + std::chrono::duration_cast<net::Nanoseconds>(std::chrono::duration<double>(seconds));
    net::PeriodicLoop loop(clock, 20ms);
    while (clock.now() < until) {
      loop.wait_next();
      if (lateral) {
        msg::PilotInput in{};
        in.lateral = *lateral;
        in.collective = 0.5f;  // in the detent: altitude hold
        in.inceptor_sample_time_ns = clock.now().count();
        pilot.write(in, net::Nanoseconds{0});
      }
      drain();
    }
  };

  fly(0.0f, 3.0);  // centred stick: hover
  ASSERT_TRUE(last.has_value());
  ASSERT_EQ(last->phase, pilcfd_msg_PHASE_FREE_FLIGHT);
  EXPECT_FALSE(last->inceptor_hold);
  double roll_trim = last->euler_rad[0];
  double height0 = -last->position_ned_m[2];

  // Lateral stick 1/3 right: 10 deg of roll attitude commanded (30 deg full stick).
  fly(1.0f / 3.0f, 5.0);
  ASSERT_TRUE(last.has_value());
  double roll_step_deg = (last->euler_rad[0] - roll_trim) * 180.0 / M_PI;
  EXPECT_NEAR(roll_step_deg, 10.0, 1.5) << "ACAH: the roll attitude follows the stick";
  EXPECT_FALSE(last->inceptor_hold);
  EXPECT_GT(last->pilot_input_sequence, 0u);

  // The stream stops: within the 0.25 s timeout the controller holds.
  fly(std::nullopt, 6.0);
  ASSERT_TRUE(last.has_value());
  EXPECT_TRUE(last->inceptor_hold) << "AircraftState must say the inceptor is lost";
  EXPECT_EQ(last->pilot_input_sequence, 0u);
  EXPECT_NEAR((last->euler_rad[0] - roll_trim) * 180.0 / M_PI, 0.0, 2.0) << "attitude back to level";
  EXPECT_NEAR(-last->position_ned_m[2], height0, 3.0) << "height held";

  // End the run cleanly.
  msg::SimCommand stop{};
  net::set_string(stop.target, "*");
  stop.kind = pilcfd_msg_CMD_STOP;
  net::set_string(stop.argument, "test done");
  command.write(stop, net::Nanoseconds{0});
  int rc = sim.wait_exit(20s);
  EXPECT_EQ(rc, 4) << "a stopped run exits 4 and says so in summary.json";
  // summary.json `faults`: the lost stream, held for; not before the 0.25 s
  // timeout, nor later than the 6 s without a stream.
  std::ifstream in(out_dir + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  ASSERT_EQ(summary["faults"].size(), 1u) << summary["faults"].dump(2);
  const nlohmann::json& f = summary["faults"][0];
  EXPECT_EQ(f["kind"], "pilot_input_lost");
  EXPECT_EQ(f["action"], "inceptor_hold");
  EXPECT_GE(f["detected_after_s"].get<double>(), 0.25);
  EXPECT_LT(f["detected_after_s"].get<double>(), 6.0);
  EXPECT_GT(f["t_s"].get<double>(), 0.0);
}

// Functional: bad PilotInput sent through DDS to a running pilcfd-sim is
// rejected and counted by reason, and the sim's Telemetry says so: this test
// is a faulty cockpit that alternates good samples with ones past its own
// writer's check (collective 1.7: out of range; lateral NaN: non-finite)
// and replays an old header (stale). The bad ones are never flown.
TEST(PilotedNode, BadPilotInputIsRejectedAndCountedByReasonInTelemetry) {
  setenv("PILCFD_DDS_DOMAIN", std::to_string(1 + (getpid() + 7) % 200).c_str(), 1);
  std::string out_dir = ::testing::TempDir() + "pilcfd_piloted_bad_" + std::to_string(getpid());
  test::PeerProcess sim(PILCFD_SIM, {"run", std::string(PILCFD_SCENARIOS) + "/piloted_hover.toml", "--pace",
                                     "realtime", "--out", out_dir});
  net::SteadyClock clock;
  net::Participant p("pilcfd-test-cockpit");
  net::Topic<msg::PilotInput> pilot_topic(p);
  net::Topic<msg::AircraftState> state_topic(p);
  net::Topic<msg::Telemetry> telemetry_topic(p);
  net::Topic<msg::SimCommand> command_topic(p);
  net::Writer<msg::PilotInput> pilot(p, pilot_topic, clock);
  net::Reader<msg::AircraftState> state(p, state_topic);
  net::Reader<msg::Telemetry> telemetry(p, telemetry_topic);
  net::Writer<msg::SimCommand> command(p, command_topic, clock);
  ASSERT_TRUE(state.wait_for_writers(1, 30s)) << "pilcfd-sim did not start publishing";

  std::optional<msg::AircraftState> last;
  std::map<std::string, std::uint64_t> counters;
  std::uint64_t rejected_samples = 0;
  auto drain = [&] {
    state.take([&](const msg::AircraftState& s) { last = s; });
    telemetry.take([&](const msg::Telemetry& t) {
      if (std::string(t.process) != "pilcfd-sim") return;
      rejected_samples = t.rejected_samples;
      for (uint32_t i = 0; i < t.counters._length; ++i) counters[t.counters._buffer[i].name] = t.counters._buffer[i].value;
    });
  };
  net::PeriodicLoop loop(clock, 20ms);
  msg::PilotInput good{};
  good.collective = 0.5f;
  msg::PilotInput replay{};
  int sent_range = 0, sent_nan = 0, sent_stale = 0;
  for (int k = 0; k < 200; ++k) {  // 4 s at 50 Hz
    loop.wait_next();
    good.inceptor_sample_time_ns = clock.now().count();
    if (k < 50 || k % 2 == 0) {
      pilot.write(good, net::Nanoseconds{0});
      if (k == 10) replay = good;  // its stamped header, sent again later
    } else if (k % 6 == 1) {
      msg::PilotInput bad = good;
      bad.collective = 1.7f;
      EXPECT_THROW(pilot.write(bad, net::Nanoseconds{0}), std::invalid_argument);
      pilot.write(bad, net::Nanoseconds{0}, net::WriteCheck::Unchecked);
      ++sent_range;
    } else if (k % 6 == 3) {
      msg::PilotInput bad = good;
      bad.lateral = std::numeric_limits<float>::quiet_NaN();
      pilot.write(bad, net::Nanoseconds{0}, net::WriteCheck::Unchecked);
      ++sent_nan;
    } else {
      pilot.forward(replay);  // an old sequence number from this writer
      ++sent_stale;
    }
    drain();
  }
  // Telemetry goes out every 0.5 s: wait for one after the last bad sample.
  auto until = clock.now() + std::chrono::duration_cast<net::Nanoseconds>(3s);
  while (clock.now() < until) {
    loop.wait_next();
    pilot.write(good, net::Nanoseconds{0});
    drain();
  }
  ASSERT_TRUE(last.has_value());
  EXPECT_FALSE(last->inceptor_hold) << "the good samples keep the stream alive";
  // The bad collective was never flown: the collective stays near the detent.
  EXPECT_LT(last->controls_pct[2], 90.0f);
  // Best-effort keep-last: a sample may be overwritten before the sim takes
  // it, so at least half and at most all of each kind are counted.
  auto near_all = [](std::uint64_t counted, int sent) { return counted * 2 >= static_cast<std::uint64_t>(sent) && counted <= static_cast<std::uint64_t>(sent); };
  EXPECT_TRUE(near_all(counters["rejected_out_of_range"], sent_range)) << counters["rejected_out_of_range"] << " of " << sent_range;
  EXPECT_TRUE(near_all(counters["rejected_non_finite"], sent_nan)) << counters["rejected_non_finite"] << " of " << sent_nan;
  EXPECT_TRUE(near_all(counters["rejected_stale"], sent_stale)) << counters["rejected_stale"] << " of " << sent_stale;
  EXPECT_EQ(rejected_samples,
            counters["rejected_out_of_range"] + counters["rejected_non_finite"] + counters["rejected_stale"]);

  msg::SimCommand stop{};
  net::set_string(stop.target, "*");
  stop.kind = pilcfd_msg_CMD_STOP;
  net::set_string(stop.argument, "test done");
  command.write(stop, net::Nanoseconds{0});
  EXPECT_EQ(sim.wait_exit(20s), 4);
}
