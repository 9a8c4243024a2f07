#include "ship_figures.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fdm/core/frames.hpp"
#include "pilcfd/common/units.hpp"
#include "flight_run.hpp"
#include "spectra.hpp"

namespace pilcfd::scenario {

namespace {

constexpr std::size_t k_min_samples = 8;

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double rms_about_mean(const std::vector<double>& v) {
  const double m = mean_of(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size()));
}

nlohmann::json number_or_null(std::optional<double> v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

}  // namespace

void ShipFigures::observe(const StepRecord& r) {
  if (r.phase != Phase::free_flight) return;
  const Eigen::Matrix3d c_ned_body =
      fdm::frames::body_to_ned(fdm::frames::quat_from_euler(r.euler_rad[0], r.euler_rad[1], r.euler_rad[2]));
  const Eigen::Vector3d hub_ned = fdm::frames::body_point_to_earth(m_hub_body_m, r.position_ned_m, c_ned_body);
  m_window.push_back({r.thrust_N, r.controls_pct, r.rates_radps[0], r.hub_gust_up_mps, -hub_ned.z(), hub_ned.head<2>()});
  const auto keep = static_cast<std::size_t>(std::lround(k_window_s / m_dt_s));
  while (m_window.size() > keep) m_window.pop_front();
}

double ShipFigures::mean_collective_pct() const {
  double s = 0.0;
  for (const Sample& x : m_window) s += x.controls_pct[2];
  return m_window.empty() ? 0.0 : s / static_cast<double>(m_window.size());
}

double ShipFigures::mean_hub_up_m() const {
  double s = 0.0;
  for (const Sample& x : m_window) s += x.hub_up_m;
  return m_window.empty() ? 0.0 : s / static_cast<double>(m_window.size());
}

Eigen::Vector2d ShipFigures::mean_hub_north_east_m() const {
  Eigen::Vector2d s = Eigen::Vector2d::Zero();
  for (const Sample& x : m_window) s += x.hub_north_east_m;
  return m_window.empty() ? s : Eigen::Vector2d(s / static_cast<double>(m_window.size()));
}

nlohmann::json ShipFigures::to_json() const {
  nlohmann::json j;
  j["figures_window_s"] = window_s();
  static const char* const axes[4] = {"lateral", "longitudinal", "collective", "pedal"};
  // Too short a window, or one holding a non-finite sample (a flight that
  // diverged): no figure rather than a wrong one, and the reason.
  const bool finite = std::all_of(m_window.begin(), m_window.end(), [](const Sample& x) {
    return std::isfinite(x.thrust_N) && std::isfinite(x.gust_up_mps) && std::isfinite(x.roll_rate_radps) && x.controls_pct.allFinite();
  });
  if (m_window.size() < k_min_samples || !finite) {
    for (const char* k : {"thrust_fluctuation_pct", "gust_psd_0p2_2hz", "thrust_psd_0p2_2hz", "control_activity",
                          "roll_dominant_hz"}) {
      j[k] = nullptr;
    }
    if (!finite) j["figures_error"] = "a non-finite sample in the window (the flight diverged)";
    return j;
  }
  std::vector<double> thrust, gust, roll;
  std::vector<double> controls[4];
  for (const Sample& x : m_window) {
    thrust.push_back(x.thrust_N);
    gust.push_back(x.gust_up_mps);
    roll.push_back(x.roll_rate_radps);
    for (int a = 0; a < 4; ++a) controls[a].push_back(x.controls_pct[a]);
  }
  const double fs = 1.0 / m_dt_s;
  const double mean_thrust = mean_of(thrust);
  j["thrust_fluctuation_pct"] = mean_thrust != 0.0 ? 100.0 * rms_about_mean(thrust) / std::abs(mean_thrust) : 0.0;
  j["thrust_psd_0p2_2hz"] = band_integral(welch_psd(thrust, fs, k_segment_s), k_band_lo_hz, k_band_hi_hz);
  j["gust_psd_0p2_2hz"] = band_integral(welch_psd(gust, fs, k_segment_s), k_band_lo_hz, k_band_hi_hz);
  j["roll_dominant_hz"] = dominant_frequency_hz(welch_psd(roll, fs, k_segment_s), k_roll_min_hz, k_roll_max_hz);
  nlohmann::json activity;
  for (int a = 0; a < 4; ++a) {
    const std::vector<double>& c = controls[a];
    double rate_sq = 0.0;
    for (std::size_t i = 1; i < c.size(); ++i) rate_sq += std::pow((c[i] - c[i - 1]) / m_dt_s, 2);
    activity[axes[a]] = {{"rms_pct", rms_about_mean(c)},
                         {"rate_rms_pct_per_s", std::sqrt(rate_sq / static_cast<double>(c.size() - 1))}};
  }
  j["control_activity"] = activity;
  return j;
}

FlatGroundCollective flat_ground_collective(const fdm::Model& model, const fdm::TrimResult& run_trim,
                                            std::optional<double> hub_height_agl_m) {
  FlatGroundCollective out;
  const fdm::Trimmer trimmer(model);
  fdm::FlightCondition fc = run_trim.condition;
  fc.climb_mps = 0.0;
  fc.hub_height_agl_m.reset();
  fc.ground_surface = nullptr;  // flat ground (IGE) or none (OGE): not the run's ship
  const fdm::TrimResult oge = trimmer.solve(fc, &run_trim);
  if (oge.converged) {
    out.oge_pct = oge.controls.collective;
  } else {
    out.error = "the OGE trim did not converge (residual " + std::to_string(oge.residual) + ")";
  }
  if (!hub_height_agl_m) return out;
  const double radius_m = model.config().main_rotor.radius_m;
  out.rotor_height_over_R = *hub_height_agl_m / radius_m;
  if (!(*hub_height_agl_m > 0.0)) {
    out.error += std::string(out.error.empty() ? "" : "; ") + "the hub is not above the ground: no IGE trim";
    return out;
  }
  fc.hub_height_agl_m = *hub_height_agl_m;
  const fdm::TrimResult ige = trimmer.solve(fc, oge.converged ? &oge : &run_trim);
  if (ige.converged) {
    out.ige_pct = ige.controls.collective;
  } else {
    out.error += std::string(out.error.empty() ? "" : "; ") + "the IGE trim did not converge (residual " +
                 std::to_string(ige.residual) + ")";
  }
  return out;
}

nlohmann::json ship_figures_json(const FlightRun& run, const ShipFigures& figures) {
  nlohmann::json j = figures.to_json();
  const Scenario& sc = run.scenario();
  nlohmann::json flat;
  if (figures.samples() == 0) {
    flat = nullptr;  // nothing flown free: nothing to compare
  } else {
    std::optional<double> height_m;
    if (sc.ship) {
      // Over a ship the surface below is the ship's top under the mean hub
      // position (the deck, the hangar roof) or the sea, on which the NED
      // origin lies.
      const ship::Geometry g = ship_geometry(*sc.ship);
      const Eigen::Vector2d ne = figures.mean_hub_north_east_m();
      const auto d = ship::deck_from_ned(g, sc.ship->placement, {ne.x(), ne.y(), 0.0});
      const auto top = ship::top_height_m(g, d[0], d[1]);
      height_m = figures.mean_hub_up_m() - (top ? g.freeboard_m + *top : 0.0);
    } else if (sc.ground_altitude_m) {
      height_m = sc.origin_altitude_m + figures.mean_hub_up_m() - *sc.ground_altitude_m;
    }
    FlatGroundCollective c;
    try {
      c = flat_ground_collective(run.model(), run.trim(), height_m);
    } catch (const std::exception& e) {
      c.error = std::string("the flat-ground trims failed: ") + e.what();
    }
    flat = {{"ige_pct", number_or_null(c.ige_pct)},
            {"oge_pct", number_or_null(c.oge_pct)},
            {"rotor_height_over_R", number_or_null(c.rotor_height_over_R)},
            {"mean_collective_pct", figures.mean_collective_pct()}};
    if (!c.error.empty()) flat["error"] = c.error;
  }
  j["collective_vs_flat_ground"] = flat;
  return j;
}

nlohmann::json airwake_summary(const std::string& file, double period_s, const Eigen::Vector3d& wind_ned_mps) {
  const double speed_mps = wind_ned_mps.head<2>().norm();
  nlohmann::json wod;
  if (speed_mps > 1e-9) {
    // The air moves along wind_ned; it comes from the opposite direction.
    // atan2 gives -180..180 deg.
    wod = units::rad_to_deg(std::atan2(-wind_ned_mps.y(), -wind_ned_mps.x()));
  }
  return {{"file", file}, {"period_s", period_s}, {"wind_kt", units::mps_to_kt(speed_mps)}, {"wind_over_deck_deg", wod}};
}

}  // namespace pilcfd::scenario
