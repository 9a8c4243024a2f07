// Functional: pilcfd-sim run of a coupled scenario against a stand-in CFD
// bridge (cfd_standin: the momentum-theory downwash of the sources it gets)
// over DDS on loopback. Checks that every exchange is answered and flown on,
// that lockstep runs are bit-identical, and that each fault (a malformed
// reply, a wrong sequence, a silent CFD, a slow CFD in realtime) makes the
// flight model fall back to its own inflow, says so, and the run goes on.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <utility>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "pilcfd/net/entities.hpp"

using namespace pilcfd;
using namespace std::chrono_literals;

namespace {

std::string scenario_file(const std::string& name, const std::string& extra_coupling, double freeze_s,
                          double free_s) {
  const std::string dir = ::testing::TempDir() + "pilcfd_coupled_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name + ".toml";
  std::ofstream(path) << "name = \"" << name << "\"\n"
                      << "[aircraft]\ndata_dir = \"" << PILCFD_SOURCE_DIR << "/data/uh60a\"\nweight_lb = 16000\n"
                      << "[environment]\naltitude_ft = 0\n[initial]\nheight_ft = 200\n"
                      << "[phases]\nfreeze_s = " << freeze_s << "\nfree_flight_s = " << free_s << "\n"
                      << "[controller]\nmode = \"position_hold\"\n"
                      << "[coupling]\nmode = \"full\"\ncfd_timeout_s = 1.0\n" << extra_coupling
                      << "[cfd.grid]\ncore_spacing_ft = 4\n"
                      << "[[checks]]\nname = \"max_position_error_ft\"\nmax = 10\n";
  return path;
}

struct CoupledRun {
  int sim_status = -1;
  std::string standin_result;
  nlohmann::json summary;
  std::vector<std::string> rows;
  std::string out_dir;
};

// Flies `scenario` against the stand-in with its `standin_args`.
CoupledRun fly(const std::string& scenario, std::vector<std::string> standin_args, const std::string& pace = "lockstep",
        const std::string& tag = "") {
  CoupledRun r;
  r.out_dir = ::testing::TempDir() + "pilcfd_coupled_run_" + std::to_string(getpid()) + tag;
  std::filesystem::remove_all(r.out_dir);
  test::PeerProcess standin(PILCFD_CFD_STANDIN, std::move(standin_args));
  EXPECT_TRUE(standin.wait_for_line("ready", 10s));
  test::PeerProcess sim(PILCFD_SIM, {"run", scenario, "--pace", pace, "--out", r.out_dir,
                                     "--cfd-startup-timeout-s", "20"});
  r.sim_status = sim.wait_exit(120s);
  standin.wait_exit(40s);
  r.standin_result = standin.line_starting("result");
  std::ifstream in(r.out_dir + "/summary.json");
  if (in) r.summary = nlohmann::json::parse(in);
  std::ifstream csv(r.out_dir + "/timeseries.csv");
  for (std::string line; std::getline(csv, line);) r.rows.push_back(line);
  return r;
}

// The inflow_source column of every row.
std::vector<std::string> inflow_column(const CoupledRun& r) {
  std::vector<std::string> out;
  if (r.rows.empty()) return out;
  std::vector<std::string> header;
  std::stringstream hs(r.rows[0]);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  const auto col = std::find(header.begin(), header.end(), "inflow_source") - header.begin();
  for (std::size_t i = 1; i < r.rows.size(); ++i) {
    std::stringstream ss(r.rows[i]);
    std::string c;
    for (long k = 0; k <= col; ++k) std::getline(ss, c, ',');
    out.push_back(c);
  }
  return out;
}

class CoupledLoop : public ::testing::Test {
 protected:
  void SetUp() override { setenv("PILCFD_DDS_DOMAIN", std::to_string(1 + (getpid() + m_offset++) % 200).c_str(), 1); }
  static inline int m_offset = 0;
};

}  // namespace

TEST_F(CoupledLoop, LockstepAnswersEveryExchangeAndFliesOnTheCfd) {
  const CoupledRun r = fly(scenario_file("coupled_ok", "", 1.0, 2.0), {});
  ASSERT_EQ(r.sim_status, 0) << r.summary.dump(2);
  const auto& s = r.summary;
  EXPECT_EQ(s["coupling"], "full");
  EXPECT_EQ(s["exchanges"].get<int>(), 150);  // 3 s at 0.02 s
  EXPECT_EQ(s["unanswered_exchanges"].get<int>(), 0);
  EXPECT_EQ(s["rejected_replies"].get<int>(), 0);
  EXPECT_EQ(s["cfd_fallbacks"].get<int>(), 0);
  EXPECT_FALSE(s["cfd_lost"].get<bool>());
  EXPECT_DOUBLE_EQ(s["free_flight_fraction_on_cfd"].get<double>(), 1.0);
  // Lockstep: the flow flown on is one exchange old at most.
  EXPECT_LE(s["max_cfd_staleness_s"].get<double>(), 0.02 + 1e-9);
  // The stand-in answers with momentum theory for the disk's own thrust: the
  // disk downwash the sim reports is that, within the 3 deg of shaft tilt and
  // the difference between the disk's and the rotor's mean thrust.
  EXPECT_NEAR(s["mean_disk_downwash_mps"].get<double>(), s["momentum_theory_vh_mps"].get<double>(),
              0.03 * s["momentum_theory_vh_mps"].get<double>());
  // Pitt-Peters keeps integrating underneath: its own hover inflow is the same momentum theory.
  EXPECT_NEAR(s["mean_pitt_peters_inflow_mps"].get<double>(), s["momentum_theory_vh_mps"].get<double>(),
              0.03 * s["momentum_theory_vh_mps"].get<double>());
  // Only the first exchange flies on the own inflow (no reply exists yet).
  const auto inflow = inflow_column(r);
  ASSERT_EQ(inflow.size(), 300u);
  EXPECT_EQ(inflow[0], "pitt_peters");
  EXPECT_EQ(inflow[1], "pitt_peters");
  for (std::size_t i = 2; i < inflow.size(); ++i) ASSERT_EQ(inflow[i], "cfd") << "row " << i;
  // The stand-in saw every request, answered each, and the final CMD_STOP.
  EXPECT_EQ(r.standin_result, "result 150 150 1");
  EXPECT_EQ(s["faults"], nlohmann::json::array());  // no fault: an empty list
  EXPECT_GT(s["process_cpu_s"]["pilcfd-sim"].get<double>(), 0.0);
  // The aircraft stays put (the stand-in's inflow is what Pitt-Peters gives in hover).
  EXPECT_LT(s["max_position_error_ft"].get<double>(), 2.0);
}

TEST_F(CoupledLoop, LockstepRunsAreBitIdentical) {
  const std::string sc = scenario_file("coupled_twice", "", 0.5, 1.5);
  const CoupledRun a = fly(sc, {}, "lockstep", "_a");
  const CoupledRun b = fly(sc, {}, "lockstep", "_b");
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_EQ(a.rows.size(), 201u);
  // Every column but the last (step_wall_s, the machine's) is identical.
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    ASSERT_EQ(a.rows[i].substr(0, a.rows[i].rfind(',')), b.rows[i].substr(0, b.rows[i].rfind(','))) << "row " << i;
  }
}

TEST_F(CoupledLoop, MalformedRepliesAreRefusedAndTheRotorFallsBackForThatExchange) {
  for (const char* fault : {"wrong_count:40", "nan:40", "wrong_seq:40"}) {
    const CoupledRun r = fly(scenario_file("coupled_bad", "", 0.5, 1.5), {"--fault", fault});
    ASSERT_EQ(r.sim_status, 0) << fault << "\n" << r.summary.dump(2);
    const auto& s = r.summary;
    EXPECT_EQ(s["rejected_replies"].get<int>(), 1) << fault;
    EXPECT_EQ(s["cfd_fallbacks"].get<int>(), 1) << fault;
    EXPECT_FALSE(s["cfd_lost"].get<bool>()) << fault;
    // Exchange 41 (rows 82, 83) is flown on the own inflow: the reply it
    // would have used (to exchange 40, the 40th request) was refused; from
    // the next reply on the rotor is back on the CFD.
    const auto inflow = inflow_column(r);
    ASSERT_EQ(inflow.size(), 200u);
    EXPECT_EQ(inflow[79], "cfd") << fault;
    EXPECT_EQ(inflow[80], "pitt_peters") << fault;
    EXPECT_EQ(inflow[81], "pitt_peters") << fault;
    EXPECT_EQ(inflow[82], "cfd") << fault;
    bool mentions = false;
    for (const auto& e : s["coupling_events"]) mentions = mentions || e.get<std::string>().find("refused") != std::string::npos;
    EXPECT_TRUE(mentions) << fault;
    // Two fault records: the rotor left the CFD, then came back; both dated
    // from the refused reply's arrival (taken while exchange 41, at 0.80 s, waited).
    ASSERT_EQ(s["faults"].size(), 2u) << fault << s["faults"].dump(2);
    EXPECT_EQ(s["faults"][0]["kind"], "cfd_reply_refused") << fault;
    EXPECT_EQ(s["faults"][0]["action"], "own_inflow") << fault;
    EXPECT_EQ(s["faults"][1]["kind"], "cfd_reply_refused") << fault;
    EXPECT_EQ(s["faults"][1]["action"], "resumed_coupling") << fault;
    for (const auto& f : s["faults"]) {
      EXPECT_NEAR(f["t_s"].get<double>(), 0.80, 1e-9) << fault;
      EXPECT_GE(f["detected_after_s"].get<double>(), 0.0) << fault;
    }
  }
}

TEST_F(CoupledLoop, SilenceLosesTheCfdAndTheRunGoesOn) {
  for (const char* fault : {"silent:31"}) {
    const auto t0 = std::chrono::steady_clock::now();
    const CoupledRun r = fly(scenario_file("coupled_lost", "", 0.5, 1.5), {"--fault", fault});
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(r.sim_status, 0) << fault << "\n" << r.summary.dump(2);
    const auto& s = r.summary;
    EXPECT_TRUE(s["cfd_lost"].get<bool>()) << fault;
    EXPECT_EQ(s["cfd_fallbacks"].get<int>(), 1) << fault;
    // The 31st request went unanswered; the 32nd exchange waited
    // cfd_timeout_s = 1 s for that reply, then flew on alone (no more requests).
    EXPECT_EQ(s["exchanges"].get<int>(), 32) << fault;
    EXPECT_EQ(s["unanswered_exchanges"].get<int>(), 2) << fault;
    const auto inflow = inflow_column(r);
    ASSERT_EQ(inflow.size(), 200u);
    EXPECT_EQ(inflow[61], "cfd") << fault;  // exchange 31, on the reply to 30
    for (std::size_t i = 62; i < inflow.size(); ++i) ASSERT_EQ(inflow[i], "pitt_peters") << fault << " row " << i;
    EXPECT_LT(s["max_position_error_ft"].get<double>(), 2.0) << fault;
    EXPECT_LT(wall_s, 30.0) << fault;  // nothing hung
    // One fault record: the CFD lost, dated from the last reply (to
    // exchange 30, taken while exchange 31 at 0.60 s waited), acted on after
    // the 1 s timeout, which cannot be more than the test saw the run take.
    ASSERT_EQ(s["faults"].size(), 1u) << fault << s["faults"].dump(2);
    EXPECT_EQ(s["faults"][0]["kind"], "bridge_lost") << fault;
    EXPECT_EQ(s["faults"][0]["action"], "own_inflow") << fault;
    EXPECT_NEAR(s["faults"][0]["t_s"].get<double>(), 0.60, 1e-9) << fault;
    EXPECT_GE(s["faults"][0]["detected_after_s"].get<double>(), 1.0) << fault;
    EXPECT_LT(s["faults"][0]["detected_after_s"].get<double>(), wall_s) << fault;
  }
}

TEST_F(CoupledLoop, RealtimeNeverWaitsAndFallsBackPastTheStalenessLimit) {
  // Every reply 50 ms late: the stand-in answers one request per 50 ms while
  // the flight model sends one per 20 ms, so the flow it answers with ages
  // past the 0.1 s limit.
  const std::string sc = scenario_file("coupled_slow", "staleness_limit_s = 0.1\n", 0.5, 1.5);
  setenv("PILCFD_DDS_DOMAIN", std::to_string(1 + (getpid() + 97) % 200).c_str(), 1);
  test::PeerProcess standin(PILCFD_CFD_STANDIN, {"--delay-ms", "50"});
  ASSERT_TRUE(standin.wait_for_line("ready", 10s));
  net::SteadyClock clock;
  net::Participant p("pilcfd-test-monitor");
  net::Subscription<msg::AircraftState> states(p);
  const std::string out = ::testing::TempDir() + "pilcfd_coupled_rt_" + std::to_string(getpid());
  test::PeerProcess sim(PILCFD_SIM, {"run", sc, "--pace", "realtime", "--out", out});
  double max_staleness = 0.0;
  bool saw_cfd = false, saw_fallback_after_cfd = false;
  std::uint32_t fallbacks = 0;
  // The pace seen from here: the sim time and this process's steady-clock
  // arrival time of the first and the last AircraftState.
  std::optional<std::pair<std::int64_t, std::chrono::steady_clock::time_point>> first, last;
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (!sim.exited() && std::chrono::steady_clock::now() < until) {
    states.wait(100ms);
    states.take([&](const msg::AircraftState& a) {
      last.emplace(a.header.sim_time_ns, std::chrono::steady_clock::now());
      if (!first) first = last;
      max_staleness = std::max(max_staleness, a.cfd_staleness_s);
      saw_cfd = saw_cfd || a.inflow_source == pilcfd_msg_INFLOW_CFD;
      saw_fallback_after_cfd = saw_fallback_after_cfd || (saw_cfd && a.inflow_source == pilcfd_msg_INFLOW_PITT_PETERS);
      fallbacks = std::max(fallbacks, a.cfd_fallbacks);
    });
  }
  ASSERT_EQ(sim.wait_exit(30s), 0);
  std::ifstream in(out + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  // The flight model kept real time, measured from outside: over the 2 s
  // flown, sim time advanced with this process's clock. Had it waited for
  // the stand-in (one reply per 50 ms against one request per 20 ms) it
  // would have run at 0.4 x; the band 0.8-1.2 leaves room for the arrival
  // jitter of two samples and a loaded machine, and still tells the two apart.
  ASSERT_TRUE(first && last);
  const double sim_span_s = 1e-9 * static_cast<double>(last->first - first->first);
  const double wall_span_s = std::chrono::duration<double>(last->second - first->second).count();
  ASSERT_GT(sim_span_s, 1.5);
  EXPECT_GE(sim_span_s / wall_span_s, 0.8) << sim_span_s << " s of sim time in " << wall_span_s << " s";
  EXPECT_LE(sim_span_s / wall_span_s, 1.2) << sim_span_s << " s of sim time in " << wall_span_s << " s";
  EXPECT_GE(s["cfd_fallbacks"].get<int>(), 1);
  bool stale_recorded = false;
  for (const auto& f : s["faults"]) {
    stale_recorded = stale_recorded || (f["kind"] == "cfd_link_stale" && f["action"] == "own_inflow");
  }
  EXPECT_TRUE(stale_recorded) << s["faults"].dump(2);
  EXPECT_LT(s["free_flight_fraction_on_cfd"].get<double>(), 1.0);
  EXPECT_LE(s["max_cfd_staleness_s"].get<double>(), 0.1 + 1e-9);  // never flown on older flow
  // AircraftState said so.
  EXPECT_GE(fallbacks, 1u);
  EXPECT_TRUE(saw_fallback_after_cfd || !saw_cfd);
  EXPECT_LE(max_staleness, 0.1 + 1e-9);
}
