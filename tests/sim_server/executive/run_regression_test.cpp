// Regression runs of pilcfd-sim run: the scenarios' own tolerances asserted on
// the summary.json they produce, determinism (the same scenario twice, and
// lockstep against scaled:5, give identical time histories), and refusal of
// bad input before any output is written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pilcfd/common/config.hpp"
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

fs::path run_dir(const std::string& name) {
  fs::path d = fs::path(::testing::TempDir()) / ("pilcfd_runs_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  return d;
}

// Runs pilcfd-sim with arguments; returns the exit code, output in `out`.
int sim(const std::string& args, std::string* out = nullptr) {
  std::string cmd = std::string(PILCFD_SIM) + " " + args + " 2>&1";
  FILE* f = popen(cmd.c_str(), "r");
  std::string text;
  char buf[4096];
  while (f != nullptr && fgets(buf, sizeof buf, f) != nullptr) text += buf;
  int status = f != nullptr ? pclose(f) : -1;
  if (out != nullptr) *out = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json summary(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in);
}

// timeseries.csv without its last column (step_wall_s, the one machine-dependent value).
std::vector<std::string> history(const fs::path& dir) {
  std::ifstream in(dir / "timeseries.csv");
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

std::string scenario(const std::string& name) { return std::string(PILCFD_SCENARIOS) + "/" + name; }

// The power-bucket band of data/uh60a/validation_bands.toml ([power_bucket]).
std::pair<double, double> power_bucket_band() {
  const auto t = pilcfd::config::Table::load(std::string(PILCFD_SCENARIOS) + "/../data/uh60a/validation_bands.toml")
                     .table("power_bucket");
  return {t.number("speed_min_kt", 0.0, 200.0), t.number("speed_max_kt", 0.0, 200.0)};
}

class RunRegression : public ::testing::Test {
 protected:
  void SetUp() override {
    // A private DDS domain: the run publishes AircraftState and Telemetry.
    setenv("PILCFD_DDS_DOMAIN", std::to_string(1 + getpid() % 200).c_str(), 1);
  }
};

}  // namespace

TEST_F(RunRegression, HoverHoldKeepsPositionAndAttitudeThroughTheGust) {
  auto dir = run_dir("hover_hold");
  std::string out;
  ASSERT_EQ(sim("run " + scenario("hover_hold.toml") + " --out " + dir.string(), &out), 0) << out;
  auto s = summary(dir);
  EXPECT_TRUE(s["passed"].get<bool>());
  EXPECT_LT(s["max_position_error_ft"].get<double>(), 5.0);
  EXPECT_LT(s["max_attitude_excursion_deg"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(s["duration_s"].get<double>(), 30.0);
  EXPECT_EQ(s["checks"].size(), 2u);
  // The gust did something: the aircraft was displaced, then brought back.
  EXPECT_GT(s["max_position_error_ft"].get<double>(), 0.5);
  EXPECT_LT(s["final_position_error_ft"].get<double>(), s["max_position_error_ft"].get<double>());
  // One row per 0.01 s step plus the header.
  EXPECT_EQ(history(dir).size(), 3001u);
  EXPECT_FALSE(fs::exists(dir / "timeseries.csv.partial"));
}

TEST_F(RunRegression, AccelerationAndApproachTrackTheirPaths) {
  for (const char* name : {"accel_10kt", "approach"}) {
    auto dir = run_dir(name);
    std::string out;
    ASSERT_EQ(sim("run " + scenario(std::string(name) + ".toml") + " --out " + dir.string(), &out), 0) << out;
    auto s = summary(dir);
    EXPECT_TRUE(s["passed"].get<bool>()) << name;
    EXPECT_LT(s["max_position_error_ft"].get<double>(), 5.0) << name;
  }
}

TEST_F(RunRegression, SameScenarioTwiceIsBitIdentical) {
  auto a = run_dir("det_a");
  auto b = run_dir("det_b");
  ASSERT_EQ(sim("run " + scenario("hover_hold.toml") + " --out " + a.string()), 0);
  ASSERT_EQ(sim("run " + scenario("hover_hold.toml") + " --out " + b.string()), 0);
  auto ha = history(a);
  auto hb = history(b);
  ASSERT_EQ(ha.size(), hb.size());
  for (std::size_t i = 0; i < ha.size(); ++i) {
    ASSERT_EQ(ha[i], hb[i]) << "row " << i;
  }
}

TEST_F(RunRegression, LockstepAndScaledPaceFlyTheSame) {
  auto a = run_dir("pace_lockstep");
  auto b = run_dir("pace_scaled");
  ASSERT_EQ(sim("run " + scenario("hover_hold.toml") + " --out " + a.string() + " --pace lockstep"), 0);
  std::string out;
  // The wall time is this test's own clock around the child process, not
  // the simulator's: 30 s of flight paced at 5 x real time cannot end in less
  // than 6 s (a lower bound only: a busy machine may make it slower). The
  // period itself is measured over DDS in test_sim_pacing.
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(sim("run " + scenario("hover_hold.toml") + " --out " + b.string() + " --pace scaled:5", &out), 0) << out;
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(history(a), history(b));
  EXPECT_GE(wall_s, 30.0 / 5.0 - 0.05);
}

TEST_F(RunRegression, TrimSweepShowsThePowerBucket) {
  auto dir = run_dir("sweep");
  std::string out;
  ASSERT_EQ(sim("run " + scenario("level_trim_sweep.toml") + " --out " + dir.string(), &out), 0) << out;
  auto s = summary(dir);
  EXPECT_TRUE(s["all_converged"].get<bool>());
  EXPECT_DOUBLE_EQ(s["density_altitude_ft"].get<double>(), 5150.0);
  // The band of the validation report (data/uh60a/validation_bands.toml);
  // the scenario's own check must be the same band.
  const auto band = power_bucket_band();
  double bucket = s["power_bucket_speed_kt"].get<double>();
  EXPECT_GE(bucket, band.first);
  EXPECT_LE(bucket, band.second);
  ASSERT_EQ(s["checks"].size(), 1u);
  EXPECT_DOUBLE_EQ(s["checks"][0]["min"].get<double>(), band.first);
  EXPECT_DOUBLE_EQ(s["checks"][0]["limit"].get<double>(), band.second);
  // A U-shaped power curve: the bucket well below hover and the fastest point.
  const auto& trims = s["trims"];
  double min_hp = 1e9;
  for (const auto& t : trims) min_hp = std::min(min_hp, t["shaft_power_hp"].get<double>());
  EXPECT_LT(min_hp, 0.75 * trims.front()["shaft_power_hp"].get<double>());
  EXPECT_LT(min_hp, trims.back()["shaft_power_hp"].get<double>());
  EXPECT_TRUE(fs::exists(dir / "trim_sweep.csv"));
}

TEST_F(RunRegression, VerticalDescentIsFlaggedInTheFlightAndTheSummary) {
  // Trimmed in a 1,000 ft/min vertical descent (0.43 v_h: inside the
  // vortex-ring region) and flown down that path for 3 s: every free-flight
  // step carries the warning; the gust-free hover hold never does.
  auto dir = run_dir("vrs");
  fs::create_directories(dir);
  const std::string toml = "name = \"vrs_descent\"\n[aircraft]\ndata_dir = \"" + std::string(PILCFD_SCENARIOS) +
                           "/../data/uh60a\"\n[environment]\naltitude_ft = 0\n[initial]\nheight_ft = 500\n"
                           "climb_fpm = -1000\n[phases]\nfree_flight_s = 3\n[controller]\nmode = \"trajectory\"\n"
                           "[[trajectory.points]]\nt_s = 0\nheight_ft = 500\nclimb_fpm = -1000\n"
                           "[[trajectory.points]]\nt_s = 3\nheight_ft = 450\nclimb_fpm = -1000\n";
  std::ofstream(dir / "vrs.toml") << toml;
  std::string out;
  ASSERT_EQ(sim("run " + (dir / "vrs.toml").string() + " --out " + (dir / "run").string(), &out), 0) << out;
  auto s = summary(dir / "run");
  EXPECT_TRUE(s["vortex_ring_warning"].get<bool>());
  EXPECT_NEAR(s["vortex_ring_time_s"].get<double>(), 3.0, 0.05);
  auto h = run_dir("hover_no_vrs");
  ASSERT_EQ(sim("run " + scenario("hover_hold.toml") + " --out " + h.string()), 0);
  EXPECT_FALSE(summary(h)["vortex_ring_warning"].get<bool>());
  EXPECT_DOUBLE_EQ(summary(h)["vortex_ring_time_s"].get<double>(), 0.0);
}

TEST_F(RunRegression, FreezeHoldsTheBodyThenFreeFlightStarts) {
  auto dir = run_dir("freeze");
  fs::create_directories(dir);
  auto file = dir / "freeze.toml";
  {
    std::ifstream in(scenario("hover_hold.toml"));
    std::stringstream ss;
    ss << in.rdbuf();
    std::string t = ss.str();
    t.replace(t.find("freeze_s = 0"), 12, "freeze_s = 3");
    t.replace(t.find("free_flight_s = 30"), 18, "free_flight_s = 5");
    t.replace(t.find("../data/uh60a"), 13, std::string(PILCFD_SCENARIOS) + "/../data/uh60a");
    std::ofstream(file) << t;
  }
  std::string out;
  ASSERT_EQ(sim("run " + file.string() + " --out " + (dir / "run").string(), &out), 0) << out;
  std::ifstream in(dir / "run" / "timeseries.csv");
  std::string line;
  std::getline(in, line);
  int freeze_rows = 0, free_rows = 0;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string t, phase, north, east, down;
    std::getline(row, t, ',');
    std::getline(row, phase, ',');
    std::getline(row, north, ',');
    std::getline(row, east, ',');
    std::getline(row, down, ',');
    if (phase == "freeze") {
      ++freeze_rows;
      // Body held at the trim point while the rotor turns.
      EXPECT_EQ(std::stod(north), 0.0) << line;
      EXPECT_EQ(std::stod(east), 0.0) << line;
      EXPECT_NEAR(std::stod(down), -200 * 0.3048, 1e-6) << line;
    } else {
      EXPECT_EQ(phase, "free_flight");
      ++free_rows;
    }
  }
  EXPECT_EQ(freeze_rows, 300);
  EXPECT_EQ(free_rows, 500);
  EXPECT_DOUBLE_EQ(summary(dir / "run")["duration_s"].get<double>(), 8.0);
}

TEST_F(RunRegression, BadInputIsRefusedBeforeAnyOutput) {
  auto dir = run_dir("bad");
  fs::create_directories(dir);
  auto bad = dir / "bad.toml";
  {
    std::ifstream in(scenario("hover_hold.toml"));
    std::stringstream ss;
    ss << in.rdbuf();
    std::string t = ss.str();
    t.replace(t.find("free_flight_s = 30"), 18, "free_flight_s = -3");
    std::ofstream(bad) << t;
  }
  auto out_dir = dir / "out";
  std::string out;
  EXPECT_EQ(sim("run " + bad.string() + " --out " + out_dir.string(), &out), 2);
  EXPECT_NE(out.find("phases.free_flight_s"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(out_dir)) << "a refused run must leave nothing behind";
  EXPECT_EQ(sim("run " + scenario("hover_hold.toml") + " --pace warp:3 --out " + out_dir.string(), &out), 2);
  EXPECT_NE(out.find("--pace"), std::string::npos) << out;
  EXPECT_EQ(sim("run " + scenario("piloted_hover.toml") + " --out " + out_dir.string(), &out), 2);
  EXPECT_NE(out.find("needs --pace realtime"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(out_dir));
}
