#pragma once
// The statistics of a solver run's steps and the report of their cost: wall
// time per step (each the slowest rank's, from the barrier that starts the
// step), phase shares, load balance, pressure cycles, substeps and the
// worst pressure residual. The first `warmup_steps` steps are run but left
// out of the timing figures (a benchmark's first touches of every array).

#include <nlohmann/json.hpp>
#include <vector>

#include "config/case_config.hpp"
#include "numerics/flow_solver.hpp"
#include "parallel/mpi_comm.hpp"
#include "run/wall_phase_timer.hpp"

namespace pilcfd::cfd {

class RunStatistics {
 public:
  explicit RunStatistics(int warmup_steps) : m_warmup_steps(warmup_steps) {}

  // Before a step: at the first timed step the timing so far is forgotten
  // (the phase timer's included).
  void begin_step(WallPhaseTimer& timer);
  // One pressure-solved (sub)step of the step.
  void record_substep(const StepReport& r);
  // After a step: its wall time on this rank and on the slowest.
  void end_step(double wall_s, double slowest_wall_s);

  long long steps() const { return m_steps_run; }
  long long substeps() const { return m_substeps; }
  long long poisson_cycles() const { return m_cycles; }

  // Collective: adds the cost keys (docs/cfd.md, 'Result JSON');
  // `source_faces` is this rank's share of the deposited forces.
  void report(nlohmann::json& j, const CaseConfig& cfg, MpiComm& comm, const WallPhaseTimer& timer,
              std::size_t source_faces) const;

 private:
  int m_warmup_steps;
  long long m_steps_run = 0;
  std::vector<double> m_wall;  // slowest rank's wall time per timed step
  double m_timed_wall = 0.0;   // this rank's, summed over the timed steps
  long long m_cycles = 0, m_substeps = 0;
  double m_worst_residual = 0.0;
};

}  // namespace pilcfd::cfd
