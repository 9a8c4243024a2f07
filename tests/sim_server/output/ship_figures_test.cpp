// The ship figures of summary.json (sim_server/output/ship_figures.hpp) on
// fabricated flights whose figures are known, and the flat-ground trims
// they are compared with.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include "fdm/aircraft/aircraft_config.hpp"
#include "fdm/aircraft/model.hpp"
#include "fdm/trim/trim.hpp"
#include "ship_figures.hpp"

using namespace pilcfd::scenario;

namespace {

constexpr double k_dt = 0.01;
const double k_two_pi = 2.0 * std::numbers::pi;
const Eigen::Vector3d k_hub_body(0.0, 0.0, -2.0);  // 2 m above the CG

// A level record at free-flight time t (the end of its step), in the freeze or not.
StepRecord record(double t_free, bool free) {
  StepRecord r;
  r.t_s = t_free + 5.0;
  r.free_flight_time_s = t_free;
  r.phase = free ? Phase::free_flight : Phase::freeze;
  r.position_ned_m = Eigen::Vector3d(0.0, 0.0, -10.0);
  return r;
}

// 5 s of freeze, then `seconds` of free flight: thrust, controls, roll rate
// and gust are sines of known amplitude and frequency. Before the last 10 s
// everything is larger, so a figure that looked there would show it.
ShipFigures fly(double seconds) {
  ShipFigures f(k_dt, k_hub_body);
  const long steps = std::lround((seconds + 5.0) / k_dt);
  for (long i = 1; i <= steps; ++i) {
    const double t = static_cast<double>(i) * k_dt - 5.0;
    StepRecord r = record(t, i > 500);
    const double early = (t < seconds - 10.0) ? 5.0 : 1.0;
    r.thrust_N = 70000.0 + early * 7000.0 * std::sin(k_two_pi * 1.0 * t);
    r.hub_gust_up_mps = early * 2.0 * std::sin(k_two_pi * 0.75 * t + 0.2);
    r.rates_radps = Eigen::Vector3d(early * (0.01 * std::sin(k_two_pi * 0.25 * t) + 0.03 * std::sin(k_two_pi * 1.25 * t)),
                                    0.0, 0.0);
    r.controls_pct = Eigen::Vector4d(50.0 + early * 4.0 * std::sin(k_two_pi * 0.5 * t), 48.0,
                                     45.0 + early * 1.0 * std::sin(k_two_pi * 2.0 * t), 35.0);
    r.position_ned_m.z() = -10.0 - early;
    f.observe(r);
  }
  return f;
}

}  // namespace

TEST(ShipFigures, TheFiguresOfKnownSinesOverTheLastTenSeconds) {
  const ShipFigures f = fly(30.0);
  const nlohmann::json j = f.to_json();
  EXPECT_NEAR(j["figures_window_s"].get<double>(), 10.0, 1e-9);
  EXPECT_EQ(f.samples(), 1000u);
  // rms of 7000 sin about 70000: 7000 / sqrt 2 / 70000 = 7.07 %.
  EXPECT_NEAR(j["thrust_fluctuation_pct"].get<double>(), 100.0 * 0.1 / std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(j["thrust_psd_0p2_2hz"].get<double>(), 7000.0 * 7000.0 / 2.0, 1e-4 * 7000.0 * 7000.0);
  EXPECT_NEAR(j["gust_psd_0p2_2hz"].get<double>(), 2.0, 1e-4);
  EXPECT_NEAR(j["roll_dominant_hz"].get<double>(), 1.25, 0.01);
  const auto& lat = j["control_activity"]["lateral"];
  EXPECT_NEAR(lat["rms_pct"].get<double>(), 4.0 / std::sqrt(2.0), 1e-3);
  // d/dt 4 sin(pi t) = 4 pi cos(pi t): rms 4 pi / sqrt 2 (the step's difference, to 0.1 %).
  EXPECT_NEAR(lat["rate_rms_pct_per_s"].get<double>(), 4.0 * k_two_pi * 0.5 / std::sqrt(2.0), 2e-3 * 8.9);
  const auto& col = j["control_activity"]["collective"];
  EXPECT_NEAR(col["rms_pct"].get<double>(), 1.0 / std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(col["rate_rms_pct_per_s"].get<double>(), k_two_pi * 2.0 / std::sqrt(2.0), 3e-3 * 8.9);
  EXPECT_NEAR(j["control_activity"]["pedal"]["rms_pct"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["control_activity"]["longitudinal"]["rate_rms_pct_per_s"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(f.mean_collective_pct(), 45.0, 1e-6);
  EXPECT_NEAR(f.mean_hub_up_m(), 11.0 + 2.0, 1e-9);  // CG 11 m up, the hub 2 m above it
}

TEST(ShipFigures, AShortFreeFlightIsAllOfItAndTheWindowSaysSo) {
  const ShipFigures f = fly(6.0);
  const nlohmann::json j = f.to_json();
  EXPECT_NEAR(j["figures_window_s"].get<double>(), 6.0, 1e-9);
  EXPECT_NEAR(j["gust_psd_0p2_2hz"].get<double>(), 2.0, 0.02);
  // 6 s in 4 s segments at half overlap: two, 0-4 and 2-6 s.
}

TEST(ShipFigures, NoFreeFlightGivesNullFigures) {
  ShipFigures f(k_dt, k_hub_body);
  for (int i = 0; i < 300; ++i) f.observe(record(-3.0 + i * k_dt, false));  // the freeze only
  const nlohmann::json j = f.to_json();
  EXPECT_EQ(j["figures_window_s"].get<double>(), 0.0);
  EXPECT_TRUE(j["thrust_fluctuation_pct"].is_null());
  EXPECT_TRUE(j["control_activity"].is_null());
}

// A flight that diverged: a non-finite sample in the window gives no
// figure and the reason, instead of an exception that would leave the run
// without a summary.json (the soak found it: welch_psd refuses NaN).
TEST(ShipFigures, ANonFiniteSampleInTheWindowGivesNullFiguresAndTheReason) {
  ShipFigures f(k_dt, k_hub_body);
  for (int i = 1; i <= 800; ++i) {
    StepRecord r = record(i * k_dt, true);
    r.thrust_N = 70000.0;
    r.controls_pct = Eigen::Vector4d(50.0, 48.0, 45.0, 35.0);
    if (i == 700) r.rates_radps.x() = std::numeric_limits<double>::quiet_NaN();
    f.observe(r);
  }
  nlohmann::json j;
  ASSERT_NO_THROW(j = f.to_json());
  for (const char* k : {"thrust_fluctuation_pct", "gust_psd_0p2_2hz", "thrust_psd_0p2_2hz", "control_activity",
                        "roll_dominant_hz"}) {
    EXPECT_TRUE(j[k].is_null()) << k;
  }
  ASSERT_TRUE(j.contains("figures_error"));
  EXPECT_NE(j["figures_error"].get<std::string>().find("non-finite"), std::string::npos);
  // The same window without the NaN has its figures.
  ShipFigures g(k_dt, k_hub_body);
  for (int i = 1; i <= 800; ++i) {
    StepRecord r = record(i * k_dt, true);
    r.thrust_N = 70000.0;
    r.controls_pct = Eigen::Vector4d(50.0, 48.0, 45.0, 35.0);
    g.observe(r);
  }
  EXPECT_NEAR(g.to_json()["thrust_fluctuation_pct"].get<double>(), 0.0, 1e-9);
  EXPECT_FALSE(g.to_json().contains("figures_error"));
}

TEST(ShipFigures, AirwakeWindOverTheDeckIsPositiveFromStarboard) {
  const double v = 25.0 * 1852.0 / 3600.0;
  auto from = [&](double deg) {
    const double r = deg * std::numbers::pi / 180.0;
    return Eigen::Vector3d(-v * std::cos(r), -v * std::sin(r), 0.0);  // blowing toward deg + 180
  };
  const nlohmann::json bow = airwake_summary("a.h5", 12.5, from(0.0));
  EXPECT_EQ(bow["file"], "a.h5");
  EXPECT_EQ(bow["period_s"].get<double>(), 12.5);
  EXPECT_NEAR(bow["wind_kt"].get<double>(), 25.0, 1e-9);
  EXPECT_NEAR(bow["wind_over_deck_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(airwake_summary("a.h5", 0.0, from(30.0))["wind_over_deck_deg"].get<double>(), 30.0, 1e-9);
  EXPECT_NEAR(airwake_summary("a.h5", 0.0, from(330.0))["wind_over_deck_deg"].get<double>(), -30.0, 1e-9);
  EXPECT_TRUE(airwake_summary("a.h5", 0.0, Eigen::Vector3d::Zero())["wind_over_deck_deg"].is_null());
}

// The flat-ground comparison: the ground effect fades with height (at 3 R
// the IGE hover needs the OGE collective), and near the ground the rotor
// needs less collective for the same thrust.
TEST(FlatGroundCollective, IgeMeetsOgeAtThreeRadiiAndIsLowerAtOne) {
  const auto cfg = pilcfd::fdm::load_aircraft(std::filesystem::path(PILCFD_SOURCE_DIR) / "data" / "uh60a");
  const pilcfd::fdm::Model model(cfg);
  const pilcfd::fdm::Trimmer trimmer(model);
  pilcfd::fdm::FlightCondition hover;
  hover.climb_mps = -1.0;  // the run's trim descended: the comparison hovers
  const pilcfd::fdm::TrimResult run_trim = trimmer.solve(hover);
  ASSERT_TRUE(run_trim.converged);
  const double r = cfg.main_rotor.radius_m;
  const FlatGroundCollective high = flat_ground_collective(model, run_trim, 3.0 * r);
  ASSERT_TRUE(high.error.empty()) << high.error;
  ASSERT_TRUE(high.ige_pct && high.oge_pct);
  EXPECT_NEAR(*high.rotor_height_over_R, 3.0, 1e-12);
  EXPECT_NEAR(*high.ige_pct, *high.oge_pct, 0.5);  // within 0.5 % of travel
  EXPECT_GT(*high.oge_pct, run_trim.controls.collective + 0.5);  // the hover needs more than the descent
  const FlatGroundCollective low = flat_ground_collective(model, run_trim, r);
  ASSERT_TRUE(low.ige_pct && low.oge_pct) << low.error;
  EXPECT_NEAR(*low.oge_pct, *high.oge_pct, 1e-9);
  EXPECT_LT(*low.ige_pct, *low.oge_pct - 1.0);
  EXPECT_LT(*low.ige_pct, *high.ige_pct);
  // No ground: the OGE only.
  const FlatGroundCollective none = flat_ground_collective(model, run_trim, std::nullopt);
  EXPECT_FALSE(none.ige_pct);
  EXPECT_FALSE(none.rotor_height_over_R);
  ASSERT_TRUE(none.oge_pct);
}
