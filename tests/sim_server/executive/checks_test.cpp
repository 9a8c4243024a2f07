// The flight executive's observers alone, fed records made by hand: the
// check table (every entry a name the scenario reader accepts, an unknown
// name refused), each check's reduction and unit, and the running figures.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "checks.hpp"
#include "observers.hpp"
#include "pilcfd/common/config.hpp"
#include "pilcfd/common/units.hpp"
#include "scenario.hpp"

using namespace pilcfd::scenario;
namespace u = pilcfd::units;

namespace {

std::filesystem::path write_case(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::path(::testing::TempDir()) / ("pilcfd_checks_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string scenario_with_check(const std::string& check) {
  return "name = \"t\"\n[aircraft]\ndata_dir = \"aircraft\"\n[environment]\naltitude_ft = 0\n[initial]\n"
         "height_ft = 200\n[phases]\nfree_flight_s = 10\n[controller]\nmode = \"position_hold\"\n"
         "[[checks]]\nname = \"" + check + "\"\nmax = 5\n";
}

// A free-flight record at free-flight time t: position error e (all of it
// in height when `vertical`), roll departure a from a level trim.
StepRecord record(double t, double e, double a, bool vertical) {
  StepRecord r;
  r.phase = Phase::free_flight;
  r.free_flight_time_s = t;
  r.reference_ned_m = vertical ? Eigen::Vector3d(0, 0, -e) : Eigen::Vector3d(e, 0, 0);
  r.position_error_m = e;
  r.euler_rad = Eigen::Vector3d(a, 0, 0);
  return r;
}

}  // namespace

TEST(FlightChecks, EveryTableEntryIsACheckTheScenarioReaderAcceptsAndAnUnknownOneIsRefused) {
  std::set<std::string> names;
  for (const CheckDefinition& d : flight_checks()) {
    EXPECT_TRUE(names.insert(std::string(d.name)).second) << d.name;
    const Scenario s = load_scenario(write_case("c.toml", scenario_with_check(std::string(d.name))));
    ASSERT_EQ(s.checks.size(), 1u);
    EXPECT_NO_THROW(FlightChecks(s.checks, 0.0, 0.0));
  }
  EXPECT_EQ(names.size(), 5u);
  EXPECT_THROW(load_scenario(write_case("bad.toml", scenario_with_check("max_speed_kt"))), pilcfd::config::ConfigError);
  EXPECT_THROW(FlightChecks({Check{"power_bucket_speed_kt", 1.0}}, 0.0, 0.0), std::invalid_argument);
  EXPECT_EQ(find_flight_check("power_bucket_speed_kt"), nullptr);
}

TEST(FlightChecks, EachReducesItsQuantityOverItsWindowInItsUnit) {
  std::vector<Check> checks;
  for (const CheckDefinition& d : flight_checks()) checks.push_back({std::string(d.name), 1e6, -1e300, 1.0});
  FlightChecks fc(checks, 0.0, 0.0);
  StepRecord freeze = record(-0.5, 100.0, 1.0, true);
  freeze.phase = Phase::freeze;
  fc.observe(freeze);                        // not free flight: never counted
  fc.observe(record(0.5, 50.0, 0.9, true));  // before after_s = 1
  fc.observe(record(1.0, 3.0, 0.1, true));
  fc.observe(record(1.5, 4.0, 0.3, false));
  fc.observe(record(2.0, 0.0, 0.2, true));
  std::map<std::string, double> v;
  for (const CheckResult& r : fc.evaluate()) {
    v[r.name] = r.value;
    EXPECT_TRUE(r.passed) << r.name;
  }
  EXPECT_DOUBLE_EQ(v["max_position_error_ft"], u::m_to_ft(4.0));
  EXPECT_DOUBLE_EQ(v["rms_position_error_ft"], u::m_to_ft(std::sqrt((9.0 + 16.0 + 0.0) / 3.0)));
  EXPECT_DOUBLE_EQ(v["final_position_error_ft"], 0.0);
  EXPECT_DOUBLE_EQ(v["max_attitude_excursion_deg"], u::rad_to_deg(0.3));
  EXPECT_DOUBLE_EQ(v["max_height_error_ft"], u::m_to_ft(3.0));  // the 4 m error was horizontal
}

TEST(FlightChecks, ACheckWithNoStepInItsWindowFails) {
  FlightChecks fc({Check{"max_position_error_ft", 1.0, -1e300, 5.0}}, 0.0, 0.0);
  fc.observe(record(1.0, 0.0, 0.0, false));
  const std::vector<CheckResult> r = fc.evaluate();
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].passed);
}

TEST(RunningFigures, FreeFlightOnlyWithMeansExtremesAndVortexRingTime) {
  RunningFigures f(0.1, 0.05, 0.01);
  StepRecord freeze = record(-0.01, 9.0, 0.0, false);
  freeze.phase = Phase::freeze;
  f.observe(freeze);
  StepRecord a = record(0.01, 3.0, 0.1, false);
  a.euler_rad[1] = 0.35;  // pitch departs 0.3 from the trim: the larger excursion
  a.controls_pct = Eigen::Vector4d(40, 50, 60, 70);
  a.power_W = 1000.0;
  a.vortex_ring_warning = true;
  StepRecord b = record(0.02, 4.0, 0.1, true);
  b.controls_pct = Eigen::Vector4d(60, 50, 40, 30);
  b.power_W = 3000.0;
  f.observe(a);
  f.observe(b);
  const FlightFigures& g = f.figures();
  EXPECT_EQ(g.samples, 2u);
  EXPECT_DOUBLE_EQ(g.max_position_error_m, 4.0);
  EXPECT_DOUBLE_EQ(g.rms_position_error_m, std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(g.final_position_error_m, 4.0);
  EXPECT_DOUBLE_EQ(g.max_height_error_m, 4.0);
  EXPECT_NEAR(g.max_attitude_excursion_rad, 0.3, 1e-15);
  EXPECT_EQ(g.mean_controls_pct, Eigen::Vector4d(50, 50, 50, 50));
  EXPECT_EQ(g.max_controls_pct, Eigen::Vector4d(60, 50, 60, 70));
  EXPECT_EQ(g.min_controls_pct, Eigen::Vector4d(40, 50, 40, 30));
  EXPECT_DOUBLE_EQ(g.mean_main_rotor_power_W, 2000.0);
  EXPECT_TRUE(g.vortex_ring_warning);
  EXPECT_DOUBLE_EQ(g.vortex_ring_time_s, 0.01);
}
