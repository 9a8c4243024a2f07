// The airwake database at the blade segments and control points: see airwake_inflow.hpp.
#include "coupling/airwake_inflow.hpp"

#include <cmath>

#include "fdm/core/frames.hpp"
#include "pilcfd/common/units.hpp"

namespace pilcfd::coupling {

namespace frames = pilcfd::fdm::frames;

AirwakeInflow::AirwakeInflow(std::shared_ptr<const AirwakeDatabase> db, const AirwakePlacement& placement,
                             const fdm::AircraftConfig& aircraft, std::vector<double> segment_r_over_R)
    : m_db(std::move(db)),
      m_place(placement),
      m_rotor(rotor_geometry_of(aircraft.main_rotor)),
      m_c_bs(frames::shaft_to_body(m_rotor.shaft_tilt_rad)),
      m_controls(control_points_of(aircraft)),
      m_seg_r(std::move(segment_r_over_R)) {}

void AirwakeInflow::set_step(const Vec3& cg_ned_m, double t_s) {
  m_cg_ned = cg_ned_m;
  m_t_s = t_s;
}

Vec3 AirwakeInflow::database_point(const Vec3& p_ned_m) const {
  return frames::ned_to_cfd() * (p_ned_m - m_place.offset_ned_m);
}

Vec3 AirwakeInflow::blade_point_body(double psi_rad, double r_m) const {
  const Vec3 p_shaft = frames::rotating_to_shaft(psi_rad) *
                       frames::blade_point_rotating(m_rotor.hinge_offset_m, r_m - m_rotor.hinge_offset_m, 0.0, 0.0);
  return frames::shaft_point_to_body(p_shaft, m_rotor.hub_body_m, m_c_bs);
}

Vec3 AirwakeInflow::perturbation_ned(const Vec3& p_ned_m, double t_s) const {
  const Vec3 p_cfd = database_point(p_ned_m);
  if (!m_db->inside(p_cfd)) return Vec3::Zero();
  // ned_to_cfd is its own inverse.
  return frames::ned_to_cfd() * m_db->velocity_cfd_mps(p_cfd, m_place.start_s + t_s) - m_place.wind_ned_mps;
}

Vec3 AirwakeInflow::perturbation_at(const Vec3& p_body_m, const Vec3& cg_ned_m, const Mat3& c_ned_body,
                                    double t_s) const {
  return perturbation_ned(frames::body_point_to_earth(p_body_m, cg_ned_m, c_ned_body), t_s);
}

void AirwakeInflow::evaluate(double azimuth_rad, const Mat3& c_ned_body, fdm::ExternalFlow& out) const {
  const Mat3 c_body_ned = c_ned_body.transpose();
  auto at_body = [&](const Vec3& p_body) {
    return Vec3(c_body_ned * perturbation_at(p_body, m_cg_ned, c_ned_body, m_t_s));
  };
  const std::size_t ns = m_seg_r.size();
  out.segments.resize(static_cast<std::size_t>(m_rotor.n_blades) * ns);
  for (int b = 0; b < m_rotor.n_blades; ++b) {
    const double psi = azimuth_rad + b * (2.0 * units::pi / m_rotor.n_blades);
    for (std::size_t k = 0; k < ns; ++k) {
      out.segments[static_cast<std::size_t>(b) * ns + k] = at_body(blade_point_body(psi, m_seg_r[k] * m_rotor.radius_m));
    }
  }
  auto control = [&](ControlPoint c) { return at_body(m_controls.position_m[static_cast<std::size_t>(c)]); };
  out.main_rotor_hub = control(ControlPoint::main_rotor_hub);
  out.fuselage = control(ControlPoint::fuselage);
  out.stabilator = control(ControlPoint::stabilator);
  out.fin = control(ControlPoint::fin);
  out.tail_rotor_hub = control(ControlPoint::tail_rotor_hub);
}

bool AirwakeInflow::covers(const Vec3& cg_ned_m, const Mat3& c_ned_body) const {
  auto in_box = [&](const Vec3& p_body) {
    return m_db->inside(database_point(frames::body_point_to_earth(p_body, cg_ned_m, c_ned_body)));
  };
  for (const Vec3& p : m_controls.position_m) {
    if (!in_box(p)) return false;
  }
  // The blade tips at four azimuths bound the disk.
  for (int q = 0; q < 4; ++q) {
    if (!in_box(blade_point_body(q * 0.5 * units::pi, m_rotor.radius_m))) return false;
  }
  return true;
}

AirwakePlacement airwake_placement_for(const scenario::AirwakeSettings& airwake, const Vec3& steady_wind_ned_mps,
                                       const std::filesystem::path& scenario_file, const AirwakeDatabase& db) {
  AirwakePlacement p;
  p.wind_ned_mps = steady_wind_ned_mps;
  p.offset_ned_m = airwake.offset_ned_m;
  p.start_s = airwake.start_s.value_or(db.first_time_s());
  if (p.start_s < db.first_time_s() || p.start_s > db.last_time_s()) {
    throw AirwakeError(scenario_file.string() + ": coupling.airwake_start_s: " + std::to_string(p.start_s) +
                       " s lies outside the record of " + db.file().string() + "; allowed: " +
                       std::to_string(db.first_time_s()) + " .. " + std::to_string(db.last_time_s()) + " s");
  }
  return p;
}

std::unique_ptr<AirwakeInflow> airwake_inflow_for(const scenario::AirwakeSettings& airwake,
                                                  const Vec3& steady_wind_ned_mps,
                                                  const std::filesystem::path& scenario_file,
                                                  const fdm::AircraftConfig& aircraft, const fdm::MainRotor& rotor) {
  auto db = std::make_shared<const AirwakeDatabase>(AirwakeDatabase::open(airwake.file));
  const AirwakePlacement p = airwake_placement_for(airwake, steady_wind_ned_mps, scenario_file, *db);
  return std::make_unique<AirwakeInflow>(std::move(db), p, aircraft, segment_radii(rotor));
}

}  // namespace pilcfd::coupling
