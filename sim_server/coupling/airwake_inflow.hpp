#pragma once
// The airwake database as the flight model's FlowField in a one-way run
// (InflowSource::airwake; docs/coupling.md, "One-way").
//
// At every integration stage each blade segment and each airframe control
// point gets the database's perturbation velocity at its own position:
//   v = C_ned_cfd v_db(p_cfd, t_db) - wind_ned      inside the database box
//   v = 0                                           outside it
// where v_db is the CFD's total air velocity, which carries the CFD's own
// free stream; the flight model applies the scenario's steady wind itself,
// so only the difference is superposed (the wind is not counted twice).
// p_cfd = C_cfd_ned (p_ned - offset_ned): the database origin sits at
// `offset_ned` in the scenario's NED frame. t_db = start_s + t (flight time
// from the start of the run, freeze included).
//
// Positions: a blade segment sits at r R along the undeflected blade in the
// shaft plane at its azimuth (flapping is left out: the coning moves the tip
// about 2 ft, a fraction of a lattice spacing), placed with the attitude of
// the stage; the CG position and the time are those of the step's start
// (set_step): over a 0.01 s step the CG moves centimetres.

#include <filesystem>
#include <memory>
#include <vector>

#include "coupling/actuator_disk.hpp"
#include "coupling/airwake_database.hpp"
#include "coupling/cfd_inflow.hpp"
#include "fdm/inflow/flow_field.hpp"
#include "scenario.hpp"

namespace pilcfd::coupling {

struct AirwakePlacement {
  Vec3 wind_ned_mps = Vec3::Zero();    // the scenario's steady wind (the flight model carries it)
  Vec3 offset_ned_m = Vec3::Zero();    // the database origin in the scenario's NED frame
  double start_s = 0.0;                // database time at flight time 0
};

class AirwakeInflow final : public fdm::FlowField {
 public:
  AirwakeInflow(std::shared_ptr<const AirwakeDatabase> db, const AirwakePlacement& placement,
                const fdm::AircraftConfig& aircraft, std::vector<double> segment_r_over_R);

  // The CG position (NED) and flight time of the step about to be flown.
  void set_step(const Vec3& cg_ned_m, double t_s);

  void evaluate(double azimuth_rad, const Mat3& c_ned_body, fdm::ExternalFlow& out) const override;

  // The perturbation (NED, m/s) at a NED point at flight time t; zero outside the box.
  Vec3 perturbation_ned(const Vec3& p_ned_m, double t_s) const;
  // The perturbation (NED) at a point of the aircraft (body axes) at this pose and time.
  Vec3 perturbation_at(const Vec3& p_body_m, const Vec3& cg_ned_m, const Mat3& c_ned_body, double t_s) const;
  // The perturbation at the fuselage reference point: what the flight
  // model takes as the free stream of its air data (FlightRun::set_air_data_extra).
  Vec3 air_data_ned(const Vec3& cg_ned_m, const Mat3& c_ned_body, double t_s) const {
    return perturbation_at(m_controls.position_m[static_cast<std::size_t>(ControlPoint::fuselage)], cg_ned_m,
                           c_ned_body, t_s);
  }
  // True if every query point of the aircraft at this pose lies in the box.
  bool covers(const Vec3& cg_ned_m, const Mat3& c_ned_body) const;

  const AirwakeDatabase& database() const { return *m_db; }
  const AirwakePlacement& placement() const { return m_place; }

 private:
  // A point in the database's frame (CFD axes about the placement offset).
  Vec3 database_point(const Vec3& p_ned_m) const;
  // The undeflected blade point at azimuth psi, radius r from the shaft, body axes.
  Vec3 blade_point_body(double psi_rad, double r_m) const;

  std::shared_ptr<const AirwakeDatabase> m_db;
  AirwakePlacement m_place;
  RotorGeometry m_rotor;
  Mat3 m_c_bs;  // shaft -> body
  ControlPointsBody m_controls;
  std::vector<double> m_seg_r;
  Vec3 m_cg_ned = Vec3::Zero();
  double m_t_s = 0.0;
};

// The placement of a one-way scenario's database: the scenario's steady
// wind, its [coupling] airwake_offset_ft and airwake_start_s (default: the
// first frame). Throws AirwakeError naming `scenario_file` and the key when
// airwake_start_s lies outside the database's record.
AirwakePlacement airwake_placement_for(const scenario::AirwakeSettings& airwake, const Vec3& steady_wind_ned_mps,
                                       const std::filesystem::path& scenario_file, const AirwakeDatabase& db);

// The field of a one-way scenario: opens and checks its database
// (airwake.file; throws AirwakeError naming the file) and places it.
std::unique_ptr<AirwakeInflow> airwake_inflow_for(const scenario::AirwakeSettings& airwake,
                                                  const Vec3& steady_wind_ned_mps,
                                                  const std::filesystem::path& scenario_file,
                                                  const fdm::AircraftConfig& aircraft, const fdm::MainRotor& rotor);

}  // namespace pilcfd::coupling
