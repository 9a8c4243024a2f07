#pragma once
// The controls of one free-flight step, from the state at its start (what a
// real flight computer sees), for the scenario's controller mode:
//   position_hold  the TrajectoryTracker to the start position and heading
//   trajectory     the TrajectoryTracker along the scenario's waypoints
//   piloted        the pilot's inceptors shaped into attitude, climb-rate and
//                  yaw-rate commands (detents hold the height and heading);
//                  with no pilot input, an attitude / height / heading hold
// then the NLDI inner loop on the linear model of the present airspeed.
// Relies on nothing but the control library and the schedule; no clock.

#include <optional>

#include "control/linear_model.hpp"
#include "control/nldi.hpp"
#include "control/outer_loops.hpp"
#include "fdm/aircraft/aircraft_config.hpp"
#include "scenario.hpp"
#include "step_record.hpp"
#include "trajectory.hpp"

namespace pilcfd::scenario {

class FlightController {
 public:
  // `start_ned_m`: the start position (the position hold's reference; a
  // trajectory must begin there, else this throws naming the key).
  FlightController(const Scenario& sc, const fdm::AircraftConfig& aircraft, const control::LinearSchedule& schedule,
                   const Eigen::Vector3d& start_ned_m);

  // Controls (% lat lon col ped) for a free-flight step. `t_free_s` is the
  // free-flight time at the start of the step; `pilot` the newest pilot
  // input (piloted mode; nullopt: the inceptor is lost, hold).
  Eigen::Vector4d controls(const control::State& xc, const control::Kinematics& kin, double t_free_s,
                           const std::optional<PilotAxes>& pilot, double dt_s);

  // Where the aircraft should be at free-flight time `t_free_s` (the
  // record's reference): the path or hold point; a piloted aircraft flying
  // on its pilot is where it is.
  Eigen::Vector3d reference_position(double t_free_s, const Eigen::Vector3d& position_ned_m) const;
  bool holding() const { return m_holding; }

 private:
  control::TrajectoryPoint reference(double t_free_s) const;
  control::InnerCommand pilot_command(const PilotAxes& a, const control::State& xc, const control::Kinematics& k);
  control::InnerCommand hold_command(const control::State& xc, const control::Kinematics& k);

  ControllerMode m_mode;
  const control::LinearSchedule& m_schedule;
  control::MassProperties m_mass;
  control::NldiController m_nldi;
  control::TrajectoryTracker m_guidance;
  std::optional<Trajectory> m_trajectory;
  bool m_engaged = false;  // the first free-flight step resets the loops
  Eigen::Vector3d m_hold_ned_m;
  double m_hold_heading_rad;
  bool m_holding = false;  // piloted: inceptor lost, holding
};

}  // namespace pilcfd::scenario
