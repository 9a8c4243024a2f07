#include "run_output.hpp"

#include <stdexcept>
#include <system_error>

#include "pilcfd/common/files.hpp"
#include "pilcfd/common/units.hpp"

namespace pilcfd::scenario {

namespace u = pilcfd::units;

const char* inflow_source_name(fdm::InflowSource s) {
  switch (s) {
    case fdm::InflowSource::external: return "cfd";
    case fdm::InflowSource::airwake: return "airwake";
    case fdm::InflowSource::pitt_peters: break;
  }
  return "pitt_peters";
}

const char* timeseries_header() {
  return "t_s,phase,north_m,east_m,down_m,v_north_mps,v_east_mps,v_down_mps,roll_deg,pitch_deg,yaw_deg,"
         "p_degps,q_degps,r_degps,lateral_pct,longitudinal_pct,collective_pct,pedal_pct,main_rotor_thrust_N,"
         "main_rotor_power_W,rotor_speed_radps,inflow_source,cfd_staleness_s,ref_north_m,ref_east_m,ref_down_m,"
         "position_error_ft,inceptor_hold,step_wall_s";
}

RunOutput::RunOutput(std::filesystem::path dir) : m_dir(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(m_dir, ec);
  if (ec) {
    throw std::runtime_error(m_dir.string() + ": cannot create the run folder: " + ec.message());
  }
  m_partial = m_dir / "timeseries.csv.partial";
  m_csv = std::fopen(m_partial.c_str(), "w");
  if (m_csv == nullptr) {
    throw std::runtime_error(m_partial.string() + ": cannot write");
  }
  std::fprintf(m_csv, "%s\n", timeseries_header());
}

RunOutput::~RunOutput() {
  if (m_csv != nullptr) {
    std::fclose(m_csv);
    std::filesystem::remove(m_partial);  // never finished: nothing half-written stays
  }
}

void RunOutput::write_row(const StepRecord& r, double step_wall_s) {
  const double d = u::deg_per_rad;
  std::fprintf(m_csv,
               "%.2f,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.3f,%.2f,"
               "%.5f,%s,%.4f,%.6f,%.6f,%.6f,%.4f,%d,%.3e\n",
               r.t_s, phase_name(r.phase).c_str(), r.position_ned_m[0], r.position_ned_m[1], r.position_ned_m[2],
               r.velocity_ned_mps[0], r.velocity_ned_mps[1], r.velocity_ned_mps[2], r.euler_rad[0] * d,
               r.euler_rad[1] * d, r.euler_rad[2] * d, r.rates_radps[0] * d, r.rates_radps[1] * d,
               r.rates_radps[2] * d, r.controls_pct[0], r.controls_pct[1], r.controls_pct[2], r.controls_pct[3],
               r.thrust_N, r.power_W, r.rotor_speed_radps,
               inflow_source_name(r.inflow_source), r.cfd_staleness_s,
               r.reference_ned_m[0],
               r.reference_ned_m[1], r.reference_ned_m[2], u::m_to_ft(r.position_error_m), r.inceptor_hold ? 1 : 0,
               step_wall_s);
}

void RunOutput::write_summary(const nlohmann::json& summary) {
  files::write_text_atomically(m_dir / "summary.json", summary.dump(2) + "\n");
}

void RunOutput::finish(const nlohmann::json& summary) {
  if (std::fclose(m_csv) != 0) {
    m_csv = nullptr;
    throw std::runtime_error(m_partial.string() + ": write failed");
  }
  m_csv = nullptr;
  files::commit(m_partial, m_dir / "timeseries.csv");
  write_summary(summary);
}

void RunOutput::fail(const std::string& error, nlohmann::json summary) {
  if (m_csv != nullptr) {
    std::fclose(m_csv);
    m_csv = nullptr;
    std::filesystem::remove(m_partial);
  }
  summary["passed"] = false;
  summary["error"] = error;
  write_summary(summary);
}

nlohmann::json summary_json(const FlightRun& run, double wall_s, std::uint64_t deadline_misses,
                            const std::string& pace) {
  const Scenario& sc = run.scenario();
  const FlightFigures& f = run.figures();
  nlohmann::json j;
  j["scenario"] = {{"name", sc.name}, {"file", sc.file.string()}, {"description", sc.description}, {"text", sc.text}};
  j["duration_s"] = run.time_s();
  j["pace"] = pace;
  j["coupling"] = "none";
  j["coupling_lag"] = "none (uncoupled: Pitt-Peters inflow, no exchange)";
  j["inflow_source"] = "pitt_peters";
  j["max_position_error_ft"] = u::m_to_ft(f.max_position_error_m);
  j["max_position_error_m"] = f.max_position_error_m;
  j["rms_position_error_ft"] = u::m_to_ft(f.rms_position_error_m);
  j["rms_position_error_m"] = f.rms_position_error_m;
  j["final_position_error_ft"] = u::m_to_ft(f.final_position_error_m);
  j["max_attitude_excursion_deg"] = u::rad_to_deg(f.max_attitude_excursion_rad);
  auto controls = [](const Eigen::Vector4d& c) {
    return nlohmann::json{{"lateral", c[0]}, {"longitudinal", c[1]}, {"collective", c[2]}, {"pedal", c[3]}};
  };
  j["mean_controls_pct"] = controls(f.mean_controls_pct);
  j["max_controls_pct"] = controls(f.max_controls_pct);
  j["min_controls_pct"] = controls(f.min_controls_pct);
  j["mean_main_rotor_power_W"] = f.mean_main_rotor_power_W;
  j["mean_main_rotor_thrust_N"] = f.mean_main_rotor_thrust_N;
  j["wall_time_s"] = wall_s;
  j["real_time_factor"] = wall_s > 0 ? run.time_s() / wall_s : 0.0;
  j["deadline_misses"] = deadline_misses;
  // Free flight in the vortex-ring state, where the Pitt-Peters inflow is not valid.
  j["vortex_ring_warning"] = f.vortex_ring_warning;
  j["vortex_ring_time_s"] = f.vortex_ring_time_s;
  // The flight model's lookups beyond a table's axes over the whole flight
  // (clamped to the edge value), per table file, every table listed
  // (docs/fdm.md "Table coverage").
  j["table_range_queries"] = run.model().table_range_queries();
  const auto& t = run.trim();
  j["trim"] = {{"converged", t.converged},
               {"residual", t.residual},
               {"controls_pct", controls(Eigen::Vector4d(t.controls.lateral, t.controls.longitudinal,
                                                         t.controls.collective, t.controls.pedal))},
               {"attitude_deg", {{"roll", u::rad_to_deg(t.roll_rad)}, {"pitch", u::rad_to_deg(t.pitch_rad)}}},
               {"main_rotor_power_hp", u::W_to_hp(t.main_power_W)},
               {"total_power_hp", u::W_to_hp(t.total_power_W)}};
  nlohmann::json checks = nlohmann::json::array();
  bool passed = true;
  for (const auto& c : run.evaluate_checks()) {
    checks.push_back({{"name", c.name}, {"value", c.value}, {"limit", c.limit}, {"passed", c.passed}});
    passed = passed && c.passed;
  }
  j["checks"] = checks;
  j["passed"] = passed && run.done();
  return j;
}

}  // namespace pilcfd::scenario
