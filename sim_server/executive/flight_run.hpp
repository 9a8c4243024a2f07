#pragma once
// The flight executive of one scenario (uncoupled at heart): trim ->
// freeze -> free flight, flown by the scenario's controller, one StepRecord
// per 0.01 s flight-model step. A plain library: no clock, no DDS. The
// executable (pilcfd-sim run, sim_server/app/flight_node.hpp) paces it,
// chooses its inflow, publishes AircraftState and feeds pilot input.
//
// Pieces: FlightSetup (flight_setup.hpp: aircraft, trim, start state,
// linear-model schedule), FlightController (flight_controller.hpp: mode,
// pilot and hold shaping, NLDI), the observers fed each record
// (observers.hpp: RunningFigures; checks.hpp: FlightChecks).
//
// One step, always in this order (why):
//   1 air        the wind of this step's free-flight time (the steady wind
//                plus the wind steps begun); the controller's air data adds
//                what the inflow part says it senses (one-way: the airwake)
//   2 controller free flight only: the controls from the state at the start
//                of the step (what a real flight computer sees); during the
//                freeze the trim controls, the body held
//   3 flight     RK4 over the step with the controls held (fdm::step)
//   4 record     the state, loads and reference at the end of the step
//   5 observers  the running figures and the checks take the record
//   6 phase      freeze -> free flight -> ended, on the step count's time

#include <cstdint>
#include <optional>
#include <vector>

#include "checks.hpp"
#include "flight_controller.hpp"
#include "flight_setup.hpp"
#include "observers.hpp"
#include "step_record.hpp"

namespace pilcfd::scenario {

class FlightRun {
 public:
  // Does all the up-front work (set_up_flight); throws with a clear message
  // if any of it fails.
  explicit FlightRun(const Scenario& sc);

  bool done() const { return m_phase == Phase::ended; }
  double time_s() const { return m_t_s; }
  // Advances one flight-model step. `pilot` is the newest pilot input for a
  // piloted scenario, or nullopt when there is none (stream stopped, inceptor
  // lost): the controller then holds the trim attitude and the height.
  const StepRecord& step(const std::optional<PilotAxes>& pilot = std::nullopt);

  // The inflow of the next steps: an external field or nullptr for the
  // flight model's own. `source` says how the field enters: external
  // (coupled: the CFD; it replaces Pitt-Peters, the ground effect and the
  // interference tables, which keep integrating underneath as the fallback)
  // or airwake (one-way: superposed on them). The field must outlive the
  // steps that use it.
  void set_flow_field(const fdm::FlowField* field, fdm::InflowSource source = fdm::InflowSource::external);
  // Air velocity (NED) that the controller's air data sees on top of the
  // wind of the scenario (one-way: the airwake at the fuselage reference
  // point, where the model's airspeed is taken), so that it senses the
  // airwake as it senses the wind and the gusts.
  void set_air_data_extra(const Eigen::Vector3d& v_ned_mps) { m_air_data_extra_ned_mps = v_ned_mps; }
  // Fill the blade-segment loads into diagnostics() after every step (the
  // actuator disk is built from them).
  void set_want_segments(bool on) { m_in.want_segments = on; }
  // The model's evaluation at the end of the last step (loads, flapping,
  // segments when asked).
  const fdm::Diagnostics& diagnostics() const { return m_diag; }
  const fdm::Model& model() const { return *m_setup.model; }
  const fdm::AircraftConfig& aircraft() const { return m_setup.aircraft; }
  const fdm::StateVector& state() const { return m_x; }
  const fdm::ModelInputs& inputs() const { return m_in; }
  std::int64_t steps() const { return m_steps; }

  const fdm::TrimResult& trim() const { return m_setup.trim; }
  const FlightFigures& figures() const { return m_figures.figures(); }
  std::vector<CheckResult> evaluate_checks() const { return m_checks.evaluate(); }
  const Scenario& scenario() const { return m_setup.scenario; }
  double dt_s() const { return m_dt_s; }

 private:
  Eigen::Vector3d wind_ned_mps(double t_free_s) const;
  void record(double t_free_s, const Eigen::Vector4d& u_pct);

  FlightSetup m_setup;
  FlightController m_controller;
  fdm::StateVector m_x;
  fdm::ModelInputs m_in;
  fdm::Diagnostics m_diag;
  double m_dt_s = 0.01;
  double m_t_s = 0.0;
  std::int64_t m_steps = 0;
  Phase m_phase = Phase::freeze;
  Eigen::Vector3d m_air_data_extra_ned_mps = Eigen::Vector3d::Zero();
  StepRecord m_rec;
  RunningFigures m_figures;
  FlightChecks m_checks;
};

}  // namespace pilcfd::scenario
