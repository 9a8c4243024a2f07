#include "trim_sweep_output.hpp"

#include <cstdio>

#include "pilcfd/common/files.hpp"
#include "pilcfd/common/units.hpp"

namespace pilcfd::scenario {

namespace u = pilcfd::units;

nlohmann::json write_trim_sweep(const Scenario& sc, const std::vector<SweepPoint>& points,
                                const std::filesystem::path& dir, double wall_s) {
  std::filesystem::create_directories(dir);
  std::string csv =
      "speed_kt,converged,residual,lateral_pct,longitudinal_pct,collective_pct,pedal_pct,roll_deg,pitch_deg,"
      "main_rotor_power_hp,total_power_hp,shaft_power_hp,main_rotor_thrust_N,tail_rotor_thrust_N,vortex_ring_warning\n";
  nlohmann::json rows = nlohmann::json::array();
  double best_power = 1e300;
  double bucket_kt = -1.0;
  bool all_converged = true;
  for (const auto& p : points) {
    const auto& t = p.trim;
    char line[512];
    std::snprintf(line, sizeof line, "%.1f,%d,%.3e,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.1f,%.1f,%.1f,%.1f,%.1f,%d\n", p.speed_kt,
                  t.converged ? 1 : 0, t.residual, t.controls.lateral, t.controls.longitudinal, t.controls.collective,
                  t.controls.pedal, u::rad_to_deg(t.roll_rad), u::rad_to_deg(t.pitch_rad), u::W_to_hp(t.main_power_W),
                  u::W_to_hp(t.total_power_W), u::W_to_hp(t.power.shaft_W), t.average.thrust_N,
                  t.average.tail_thrust_N, t.vortex_ring.warning ? 1 : 0);
    csv += line;
    all_converged = all_converged && t.converged;
    // The bucket is the minimum of the engine shaft power (rotors and losses).
    if (t.converged && t.power.shaft_W < best_power) {
      best_power = t.power.shaft_W;
      bucket_kt = p.speed_kt;
    }
    rows.push_back({{"speed_kt", p.speed_kt},
                    {"converged", t.converged},
                    {"residual", t.residual},
                    {"controls_pct",
                     {{"lateral", t.controls.lateral},
                      {"longitudinal", t.controls.longitudinal},
                      {"collective", t.controls.collective},
                      {"pedal", t.controls.pedal}}},
                    {"attitude_deg", {{"roll", u::rad_to_deg(t.roll_rad)}, {"pitch", u::rad_to_deg(t.pitch_rad)}}},
                    {"total_power_hp", u::W_to_hp(t.total_power_W)},
                    {"shaft_power_hp", u::W_to_hp(t.power.shaft_W)},
                    {"vortex_ring_warning", t.vortex_ring.warning}});
  }
  nlohmann::json j;
  j["scenario"] = {{"name", sc.name}, {"file", sc.file.string()}, {"description", sc.description}, {"text", sc.text}};
  j["kind"] = "trim_sweep";
  j["coupling"] = "none";
  j["loading"] = sc.loading.empty() ? "default" : sc.loading;
  j["density_altitude_ft"] = u::m_to_ft(sc.density_altitude_m.value_or(sc.origin_altitude_m));
  j["trims"] = rows;
  j["power_bucket_speed_kt"] = bucket_kt;
  j["all_converged"] = all_converged;
  j["wall_time_s"] = wall_s;
  nlohmann::json checks = nlohmann::json::array();
  bool passed = all_converged;
  for (const auto& c : sc.checks) {
    bool ok = bucket_kt >= c.min && bucket_kt <= c.limit;
    checks.push_back({{"name", c.name}, {"value", bucket_kt}, {"min", c.min}, {"limit", c.limit}, {"passed", ok}});
    passed = passed && ok;
  }
  j["checks"] = checks;
  j["passed"] = passed;
  files::write_text_atomically(dir / "trim_sweep.csv", csv);
  files::write_text_atomically(dir / "summary.json", j.dump(2) + "\n");
  return j;
}

}  // namespace pilcfd::scenario
