// The interop profile with a foreign DDS vendor (docs/deploy.md "Foreign DDS
// readers"): pilcfd-fastdds-echo, built on Debian's Fast DDS 2.9 from
// idl/interop_state.idl, reads AircraftStateInterop written by Cyclone
// through the net layer, and its echo (Fast DDS writing the same type) is
// read back by Cyclone; then pilcfd-sim publishes the mirror at its rate.
// Skipped where the tool is not built (Fast DDS or fastddsgen missing).
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "pilcfd/net/entities.hpp"
#include "pilcfd/net/interop.hpp"
#include "samples.hpp"

using namespace pilcfd;
using namespace std::chrono_literals;

namespace {

#ifdef PILCFD_FASTDDS_ECHO
const char* const k_echo = PILCFD_FASTDDS_ECHO;
#else
const char* const k_echo = nullptr;
#endif

#define SKIP_WITHOUT_FASTDDS()                                                                          \
  if (k_echo == nullptr) {                                                                              \
    GTEST_SKIP() << "pilcfd-fastdds-echo is not built: Fast DDS, Fast CDR or fastddsgen was not found " \
                    "at configure time (deploy/install-deps.sh installs them)";                         \
  }

class FastddsInterop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { test::use_private_domain(); }
  void SetUp() override {
    m_dir = std::filesystem::temp_directory_path() /
            ("pilcfd_interop_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(m_dir);
    std::filesystem::create_directories(m_dir);
  }
  void TearDown() override { std::filesystem::remove_all(m_dir); }
  std::filesystem::path m_dir;
};

template <std::size_t N, class V>
void read_array(const nlohmann::json& j, const char* name, V (&dst)[N]) {
  ASSERT_EQ(j.at(name).size(), N) << name;
  for (std::size_t i = 0; i < N; ++i)
    dst[i] = j.at(name)[i].get<V>();
}

// A sample as the Fast DDS tool decoded and printed it.
msg::AircraftStateInterop from_json(const nlohmann::json& j) {
  msg::AircraftStateInterop s{};
  s.sequence_number = j.at("sequence_number").get<std::uint64_t>();
  s.sim_time_ns = j.at("sim_time_ns").get<std::int64_t>();
  s.source_wall_time_ns = j.at("source_wall_time_ns").get<std::int64_t>();
  s.source_id = j.at("source_id").get<std::uint32_t>();
  s.aircraft_id = j.at("aircraft_id").get<std::uint32_t>();
  read_array(j, "position_ned_m", s.position_ned_m);
  s.latitude_deg = j.at("latitude_deg").get<double>();
  s.longitude_deg = j.at("longitude_deg").get<double>();
  s.altitude_msl_m = j.at("altitude_msl_m").get<double>();
  s.height_agl_m = j.at("height_agl_m").get<double>();
  read_array(j, "velocity_ned_mps", s.velocity_ned_mps);
  read_array(j, "velocity_body_mps", s.velocity_body_mps);
  read_array(j, "quaternion_body_to_ned", s.quaternion_body_to_ned);
  read_array(j, "euler_rad", s.euler_rad);
  read_array(j, "body_rates_radps", s.body_rates_radps);
  read_array(j, "acceleration_body_mps2", s.acceleration_body_mps2);
  for (std::size_t i = 0; i < 4; ++i)
    s.controls_pct[i] = static_cast<float>(j.at("controls_pct")[i].get<double>());
  s.rotor_speed_radps = j.at("rotor_speed_radps").get<double>();
  s.main_rotor_thrust_N = j.at("main_rotor_thrust_N").get<double>();
  s.main_rotor_power_W = j.at("main_rotor_power_W").get<double>();
  s.phase = j.at("phase").get<std::uint8_t>();
  s.inflow_source = j.at("inflow_source").get<std::uint8_t>();
  s.inceptor_hold = j.at("inceptor_hold").get<bool>();
  s.vortex_ring_warning = j.at("vortex_ring_warning").get<bool>();
  s.cfd_staleness_s = j.at("cfd_staleness_s").get<double>();
  s.cfd_fallbacks = j.at("cfd_fallbacks").get<std::uint32_t>();
  return s;
}

// A 2.5 s hover (0.5 s freeze, 2 s free flight): 25 steps due at 10 Hz.
std::filesystem::path write_hover(const std::filesystem::path& dir) {
  const auto scenario = dir / "interop_hover.toml";
  std::ofstream(scenario)
      << "name = \"interop_hover\"\ndescription = \"2.5 s hover for the interop profile\"\n"
      << "[aircraft]\ndata_dir = \"" << PILCFD_SOURCE_DIR << "/data/uh60a\"\nweight_lb = 16000\n"
      << "[environment]\naltitude_ft = 0\n[initial]\nspeed_kt = 0\nheight_ft = 200\n"
      << "heading_deg = 0\n[phases]\nfreeze_s = 0.5\nfree_flight_s = 2\n"
      << "[controller]\nmode = \"position_hold\"\n";
  return scenario;
}

std::vector<msg::AircraftStateInterop> read_lines(const std::filesystem::path& f) {
  std::vector<msg::AircraftStateInterop> out;
  std::ifstream in(f);
  for (std::string line; std::getline(in, line);)
    out.push_back(from_json(nlohmann::json::parse(line)));
  return out;
}

}  // namespace

// Cyclone -> Fast DDS -> Cyclone: every field of every sample arrives equal,
// in the tool's own decoding (its JSON lines) and after its echo; none lost.
TEST_F(FastddsInterop, EveryFieldCrossesBothWays) {
  SKIP_WITHOUT_FASTDDS();
  constexpr unsigned k_count = 40;
  const auto lines = m_dir / "samples.jsonl";
  const std::string echo_topic = std::string(net::TopicTraits<msg::AircraftStateInterop>::name) + "_echo";
  auto tool = test::with_messages(k_echo, {"--count", std::to_string(k_count), "--timeout-s", "60", "--out",
                                           lines.string(), "--echo-topic", echo_topic});
  ASSERT_TRUE(tool.wait_for_line("ready", 20s)) << tool.output();
  net::SteadyClock clock;
  net::Participant p("fastdds_interop_test");
  net::Publication<msg::AircraftStateInterop> writer(p, clock);
  net::Subscription<msg::AircraftStateInterop> back(p, net::QosProfile::Interop, echo_topic);
  ASSERT_TRUE(writer.wait_for_readers(1, 20s)) << "Fast DDS reader never matched\n" << tool.output();
  ASSERT_TRUE(back.wait_for_writers(1, 20s)) << "Fast DDS echo writer never matched\n" << tool.output();
  std::vector<msg::AircraftStateInterop> sent(k_count);
  unsigned got = 0, matched = 0;
  for (unsigned k = 0; k < k_count; ++k) {
    test::fill(sent[k], k + 1);
    writer.write(sent[k], net::Nanoseconds{100'000'000LL * (k + 1)});
    // One at a time: the profile is keep-last 1 (the newest state wins).
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (got <= k && std::chrono::steady_clock::now() < until) {
      back.wait(20ms);
      back.take([&](const msg::AircraftStateInterop& s) {
        const auto idx = static_cast<unsigned>(s.sequence_number - 1);
        ASSERT_LT(idx, k_count);
        EXPECT_TRUE(test::same(s, sent[idx])) << "echo of sample " << idx << " differs";
        matched += test::same(s, sent[idx]) ? 1 : 0;
        ++got;
      });
    }
  }
  EXPECT_EQ(got, k_count);
  EXPECT_EQ(matched, k_count);
  EXPECT_EQ(back.counters().lost, 0u);
  EXPECT_EQ(back.counters().rejected, 0u);
  ASSERT_EQ(tool.wait_exit(20s), 0) << tool.output();
  EXPECT_NE(tool.output().find(std::to_string(k_count) + " samples on pilcfd_AircraftStateInterop"),
            std::string::npos)
      << tool.output();
  EXPECT_NE(tool.output().find(" 0 lost"), std::string::npos) << tool.output();
  const auto decoded = read_lines(lines);
  ASSERT_EQ(decoded.size(), k_count);
  for (unsigned k = 0; k < k_count; ++k) {
    EXPECT_TRUE(test::same(decoded[k], sent[k])) << "Fast DDS decoded sample " << k << " differently";
  }
  // The octets took every value they may: 0..3 each.
  std::set<int> phases, inflows;
  for (const auto& s : decoded) {
    phases.insert(s.phase);
    inflows.insert(s.inflow_source);
  }
  EXPECT_EQ(phases.size(), 4u);
  EXPECT_EQ(inflows.size(), 4u);
}

// pilcfd-sim run --interop-rate-hz 10 (realtime, 2.5 s): the tool sees the
// sim's mirror at 10 Hz with no gap up to the last sample (25 due steps and
// the PHASE_ENDED state: sequence 26), and each mirror equals, field by
// field, the AircraftState of the same step that a Cyclone reader took.
TEST_F(FastddsInterop, SimPublishesTheMirrorAtItsRate) {
  SKIP_WITHOUT_FASTDDS();
  const auto scenario = write_hover(m_dir);
  const auto lines = m_dir / "sim.jsonl";
  auto tool = test::with_messages(k_echo, {"--count", "0", "--timeout-s", "60", "--out", lines.string()});
  ASSERT_TRUE(tool.wait_for_line("ready", 20s)) << tool.output();
  net::Participant p("fastdds_interop_test");
  net::Subscription<msg::AircraftState> states(p, net::QosProfile::StateHistory);
  std::map<std::pair<std::int64_t, int>, msg::AircraftState> by_time;  // (sim time, phase)
  auto sim =
      test::with_messages(PILCFD_SIM, {"run", scenario.string(), "--out", (m_dir / "run").string(), "--pace",
                                       "realtime", "--interop-rate-hz", "10", "--progress", "none"});
  while (!sim.exited()) {
    states.wait(20ms);
    states.take([&](const msg::AircraftState& s) { by_time[{s.header.sim_time_ns, s.phase}] = s; });
  }
  states.take([&](const msg::AircraftState& s) { by_time[{s.header.sim_time_ns, s.phase}] = s; });
  ASSERT_EQ(sim.wait_exit(1s), 0) << sim.output();
  std::this_thread::sleep_for(500ms);  // the last samples reach the tool
  tool.send_signal(SIGTERM);
  ASSERT_EQ(tool.wait_exit(10s), 0) << tool.output();
  const auto decoded = read_lines(lines);
  ASSERT_GE(decoded.size(), 10u) << "discovery took most of the run?\n" << tool.output();
  EXPECT_EQ(decoded.back().sequence_number, 26u);
  EXPECT_EQ(decoded.back().phase, pilcfd_msg_INTEROP_PHASE_ENDED);
  EXPECT_EQ(decoded.back().sim_time_ns, 2'500'000'000LL);
  EXPECT_NE(tool.output().find(" 0 lost"), std::string::npos) << tool.output();
  unsigned compared = 0;
  for (std::size_t i = 0; i < decoded.size(); ++i) {
    const auto& d = decoded[i];
    if (i > 0) {
      EXPECT_EQ(d.sequence_number, decoded[i - 1].sequence_number + 1) << "a gap before sample " << i;
    }
    EXPECT_EQ(d.sim_time_ns % 100'000'000, 0) << "sample " << d.sequence_number << " off the 10 Hz grid";
    if (d.phase != pilcfd_msg_INTEROP_PHASE_ENDED) {
      EXPECT_EQ(d.sim_time_ns, 100'000'000LL * static_cast<std::int64_t>(d.sequence_number));
    }
    const auto it = by_time.find({d.sim_time_ns, d.phase});
    if (it == by_time.end())
      continue;  // a state the Cyclone reader had not yet discovered
    msg::AircraftStateInterop expected = net::interop_mirror(it->second);
    net::set_header(expected, net::header_of(d));  // the mirror's writer numbers its own samples
    EXPECT_TRUE(test::same(d, expected)) << "mirror at t = " << d.sim_time_ns << " ns differs from the state";
    ++compared;
  }
  EXPECT_GE(compared, 10u);
  EXPECT_TRUE(std::any_of(decoded.begin(), decoded.end(), [](const msg::AircraftStateInterop& s) {
    return s.phase == pilcfd_msg_INTEROP_PHASE_FREE_FLIGHT;
  }));
}

// Bad command lines: status 2 and one message naming the option, before
// anything is created; the sim refuses a rate outside 0..100 Hz.
TEST_F(FastddsInterop, BadOptionsExitWithStatus2) {
  SKIP_WITHOUT_FASTDDS();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--count", "-1"}, "--count"},          {{"--domain", "231"}, "--domain"},
      {{"--peer", "host"}, "--peer"},          {{"--timeout-s", "nan"}, "--timeout-s"},
      {{"--bogus", "1"}, "--bogus"},           {{"--count"}, "--count"},
      {{"--peer-range", "0"}, "--peer-range"},
  };
  for (const auto& [args, option] : cases) {
    auto tool = test::with_messages(k_echo, args);
    EXPECT_EQ(tool.wait_exit(10s), 2) << args[0] << "\n" << tool.output();
    EXPECT_NE(tool.output().find(option), std::string::npos) << tool.output();
    EXPECT_EQ(tool.output().find("ready"), std::string::npos) << tool.output();
  }
  auto sim = test::with_messages(PILCFD_SIM, {"run", PILCFD_SOURCE_DIR "/scenarios/hover_hold.toml", "--out",
                                              (m_dir / "refused").string(), "--interop-rate-hz", "101"});
  EXPECT_EQ(sim.wait_exit(20s), 2) << sim.output();
  EXPECT_NE(sim.output().find("--interop-rate-hz"), std::string::npos) << sim.output();
  EXPECT_FALSE(std::filesystem::exists(m_dir / "refused"));
}

// Across lab hosts (deploy/lab/foreign_reader.sh): the sim on host `sim`
// with its lab Cyclone configuration, the Fast DDS tool on host `cockpit`
// with the sim's address as its one peer. The tool was ready before the sim
// started, so it sees every sample from its match on: no gap up to
// sequence 26, on the 10 Hz grid, each in its phase; the match comes within
// the first 1.5 s of flight (observed: at once, or after about 1 s, when the
// first discovery exchange is not answered and the next one is). Skipped
// where network namespaces are not permitted.
TEST_F(FastddsInterop, AcrossLabHostsInNamespaces) {
  SKIP_WITHOUT_FASTDDS();
  if (std::system("unshare --net true >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "network namespaces are not permitted here (unshare --net fails): the lab needs root";
  }
  const auto scenario = write_hover(m_dir);
  const std::string lab = "i19fr" + std::to_string(getpid());
  auto run = test::with_messages(
      "/usr/bin/env", {"PILCFD_LAB=" + lab, "bash", PILCFD_SOURCE_DIR "/deploy/lab/foreign_reader.sh",
                       PILCFD_BUILD_DIR, scenario.string(), (m_dir / "lab").string(), "10", "realtime"});
  ASSERT_EQ(run.wait_exit(120s), 0) << run.output();
  EXPECT_NE(run.output().find(" 0 lost"), std::string::npos) << run.output();
  const auto decoded = read_lines(m_dir / "lab" / "echo.jsonl");
  ASSERT_FALSE(decoded.empty()) << run.output();
  const std::uint64_t first = decoded.front().sequence_number;
  EXPECT_LE(first, 15u) << "the Fast DDS reader matched the sim only after " << first - 1 << " samples";
  ASSERT_EQ(decoded.size(), 27u - first) << run.output();
  for (std::size_t i = 0; i < decoded.size(); ++i) {
    const std::uint64_t seq = first + i;
    EXPECT_EQ(decoded[i].sequence_number, seq);
    EXPECT_EQ(decoded[i].sim_time_ns,
              100'000'000LL * static_cast<std::int64_t>(std::min<std::uint64_t>(seq, 25)));
    EXPECT_EQ(decoded[i].phase, seq <= 5   ? pilcfd_msg_INTEROP_PHASE_FREEZE
                                : seq < 26 ? pilcfd_msg_INTEROP_PHASE_FREE_FLIGHT
                                           : pilcfd_msg_INTEROP_PHASE_ENDED)
        << "sample " << seq;
  }
  // No namespace of this lab is left.
  EXPECT_NE(std::system(("ip netns list | grep -q '^" + lab + "-'").c_str()), 0)
      << "lab " << lab << " left behind";
}

// The known failure the profile exists for: Cyclone writes the project's
// @appendable AircraftState as XCDR2, which Fast CDR 1.0 does not read. A
// Fast DDS participant with readers of both types (fastdds_appendable_probe)
// gets every AircraftStateInterop sample, so discovery and transport work;
// of the AircraftState samples written beside them it decodes none as sent
// (on Debian 12 none arrives: Cyclone's writer never matches the reader,
// though Fast DDS counts the writer as matched).
// Should a Fast DDS version read them, this fails: the profile's reason is
// then gone and docs/deploy.md must say so.
TEST_F(FastddsInterop, WhyTheProfileExists) {
  SKIP_WITHOUT_FASTDDS();
#ifdef PILCFD_FASTDDS_PROBE
  constexpr unsigned k_count = 20;
  test::PeerProcess probe(PILCFD_FASTDDS_PROBE, {});
  ASSERT_TRUE(probe.wait_for_line("ready", 20s)) << probe.output();
  net::SteadyClock clock;
  net::Participant p("fastdds_interop_test");
  net::Publication<msg::AircraftStateInterop> interop(p, clock);
  net::Publication<msg::AircraftState> state(p, clock);
  ASSERT_TRUE(interop.wait_for_readers(1, 20s)) << "the probe's interop reader never matched";
  const bool state_matched = state.wait_for_readers(1, 5s);
  std::vector<msg::AircraftState> sent(k_count);
  for (unsigned k = 0; k < k_count; ++k) {
    msg::AircraftStateInterop m;
    test::fill(m, k + 1);
    interop.write(m, net::Nanoseconds{100'000'000LL * (k + 1)});
    test::fill(sent[k], k + 1);
    state.write(sent[k], net::Nanoseconds{100'000'000LL * (k + 1)});
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(1s);
  probe.send_signal(SIGTERM);
  ASSERT_EQ(probe.wait_exit(10s), 0) << probe.output();
  EXPECT_EQ(probe.line_starting("interop matched"), "interop matched 1 samples " + std::to_string(k_count))
      << probe.output();
  // Matched or not (Fast DDS may refuse the XCDR2 writer at discovery or drop
  // its samples when decoding), no sample arrives as it was sent.
  std::istringstream lines(probe.output());
  unsigned decoded_as_sent = 0;
  for (std::string l; std::getline(lines, l);) {
    unsigned long long seq = 0;
    unsigned id = 0;
    double north = 0;
    if (std::sscanf(l.c_str(), "appendable sample sequence %llu aircraft_id %u north_m %lf", &seq, &id,
                    &north) == 3 &&
        seq >= 1 && seq <= k_count) {
      decoded_as_sent +=
          (id == sent[seq - 1].aircraft_id && north == sent[seq - 1].position_ned_m[0]) ? 1 : 0;
    }
  }
  EXPECT_EQ(decoded_as_sent, 0u) << probe.output();
  std::cerr << "Fast DDS and the @appendable AircraftState: writer "
            << (state_matched ? "matched" : "not matched") << "; "
            << probe.line_starting("appendable matched") << "\n";
#else
  GTEST_SKIP() << "fastdds_appendable_probe is not built";
#endif
}
