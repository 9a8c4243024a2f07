#pragma once
// The run's own probes and diagnostics, sampled after every time step (the
// sampling phase of the step; see run/solver_run.hpp) and reported with the
// run's figures:
//   - disk history: the mean inflow through the prescribed disk's plane
//     points (along -normal) after every step;
//   - wake: the same mean over the contracted wake (r < 0.7 R) at depths
//     0.5, 1, 1.5 and 2 R below the disk (those inside the domain);
//   - probe lines: the velocity at the [[cfd.output.probe_line]] points,
//     averaged from average_from_s;
//   - the largest CFL number seen, where and when (step start);
//   - the divergence left by the last projection (read at report time).
// Sampling reads the solver only; every rank takes part (sample_velocity is
// collective) and ends with the same values.

#include <array>
#include <nlohmann/json.hpp>
#include <vector>

#include "config/case_config.hpp"
#include "numerics/flow_solver.hpp"
#include "numerics/phase_timer.hpp"

namespace pilcfd::cfd {

class RunDiagnostics {
 public:
  explicit RunDiagnostics(const CaseConfig& cfg);

  // The CFL number of a step, in the cell at `at_m`, the step starting at `time_s`.
  void observe_cfl(double cfl, const std::array<double, 3>& at_m, double time_s);
  // Collective: samples the probes after a step (timed as Phase::sampling).
  void sample(const FlowSolver& solver, PhaseTimer* timer);
  // Adds the diagnostics' keys (docs/cfd.md, 'Result JSON') for a run of
  // `steps` steps so far.
  void report(nlohmann::json& j, const FlowSolver& solver, long long steps) const;

 private:
  const CaseConfig& m_cfg;
  std::vector<std::array<double, 3>> m_disk_points;
  std::vector<std::array<double, 3>> m_probe_points;  // every depth's points, depth after depth
  std::vector<double> m_probe_depths_over_r;
  std::vector<std::array<double, 3>> m_line_points;  // every probe line's points, line after line

  std::vector<double> m_disk_v;                 // mean disk inflow after each step, m/s
  std::vector<std::vector<double>> m_probe_v;   // per depth: mean wake inflow after each step, m/s
  std::vector<std::array<double, 3>> m_line_sum;
  long long m_line_count = 0;
  double m_cfl_seen = 0.0;
  std::array<double, 3> m_cfl_seen_at{};
  double m_cfl_seen_t = 0.0;
};

}  // namespace pilcfd::cfd
