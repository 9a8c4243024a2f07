#pragma once
// A solver run in three parts: set-up (the constructor builds the
// decomposition, grid block, mask, flow solver and prescribed sources from a
// CaseConfig), advance (one exchange: the CFD moves on by a whole number of
// time steps with the sources it is given, held through the exchange), and
// reporting (the figures of the run as JSON). The standalone run() is
// advance() with the prescribed sources, one step at a time, then report().
// The coupled run calls advance() once per RotorSources with that exchange's
// sources and samples the velocity at its query points after it.
//
// Each time step calls its phases in this fixed order:
//   1. sources     the exchange's sources onto the faces (first step of the
//                  exchange only: they are held through it)
//   2. convection  CFL check (refuse, or substep when asked), then the
//      + projection RK stages, each convection followed by its projection
//   3. sampling    the run's own diagnostics (disk plane, wake probes,
//                  probe lines)
//   4. output      slices, VTK, airwake frames, checkpoint
// Sources come first because the step integrates their force; sampling
// follows the step so the flight model gets the velocity at t_k+1; output
// last so files show the sampled state.

#include <mpi.h>

#include <array>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "config/case_config.hpp"
#include "io/airwake_hdf5.hpp"
#include "numerics/flow_solver.hpp"
#include "parallel/mpi_comm.hpp"
#include "sources/deposit.hpp"
#include "sources/locator.hpp"
#include "sources/source_point.hpp"

namespace pilcfd::cfd {

struct RunOptions {
  long long steps = -1;           // steps run() runs (-1: the scenario's)
  std::filesystem::path out_dir;  // overrides cfd.output.dir when set
  bool write_outputs = true;      // slices, VTK, airwake, checkpoints
  int warmup_steps = 0;           // steps left out of the timing statistics
};

// What one advance() did (the same on every rank).
struct AdvanceReport {
  int steps = 0;
  int substeps = 0;
  int poisson_cycles = 0;
  double wall_s = 0.0;  // its steps' wall time (each the slowest rank's, from the barrier that starts it)
};

class SolverRun {
 public:
  // Collective over `comm`. Throws config::ConfigError / std::runtime_error
  // before any step for a case it cannot run.
  SolverRun(CaseConfig cfg, MPI_Comm comm, RunOptions opt);
  ~SolverRun();
  SolverRun(const SolverRun&) = delete;
  SolverRun& operator=(const SolverRun&) = delete;

  // Collective. Advances by `advance_s`, a whole number of time steps
  // (std::invalid_argument otherwise), with `sources` (every rank passes the
  // points it may hold; each deposits what falls on its faces).
  AdvanceReport advance(std::span<const SourcePoint> sources, double advance_s);
  // The same with the sources already planned on this rank (deposition()
  // and locator(); the coupled run plans on its search thread).
  AdvanceReport advance(const DepositPlan& plan, double advance_s);
  // Collective: writes the outputs due at the end of the run (the last
  // step's slices, VTK, checkpoint) and closes the airwake file.
  void finish();
  // Collective: the figures of the run so far (the keys of docs/cfd.md,
  // 'Result JSON').
  nlohmann::json report() const;

  // The standalone run: the prescribed sources for the scenario's (or
  // RunOptions') number of steps, finish(), report().
  nlohmann::json run();

  // Whole time steps in an exchange of `advance_s`, or -1 if it is not a
  // whole number of dt_s.
  long long steps_in(double advance_s) const;

  // Called at the start of every phase of a step (main thread): the
  // coupled run progresses its non-blocking receives there, so exchange
  // k+1 arrives while step k runs. Empty: none.
  void set_progress(std::function<void()> hook);

  FlowSolver& solver() { return *m_solver; }
  const FlowSolver& solver() const { return *m_solver; }
  MpiComm& comm() { return *m_comm; }
  const CaseConfig& config() const { return m_cfg; }
  const CellLocator& locator() const { return *m_locator; }
  const ForceDeposition& deposition() const { return *m_deposition; }
  const std::vector<SourcePoint>& prescribed_sources() const { return m_sources; }

 private:
  class Timer;
  // One time step of dt with the forces already deposited.
  void time_step();
  // Reports a pressure solve that ended above its tolerance; throws past
  // poisson_failure_limit.
  void poisson_failed(const StepReport& r);
  void diagnostics();
  void output(bool last);
  CaseConfig m_cfg;
  RunOptions m_opt;
  std::filesystem::path m_out;
  std::unique_ptr<MpiComm> m_comm;
  std::unique_ptr<Timer> m_timer;
  std::unique_ptr<FlowSolver> m_solver;
  std::unique_ptr<CellLocator> m_locator;
  std::unique_ptr<ForceDeposition> m_deposition;
  std::unique_ptr<AirwakeWriter> m_airwake;
  std::vector<SourcePoint> m_sources;
  DepositPlan m_plan;  // the exchange's deposition (storage kept between exchanges)
  std::vector<std::array<double, 3>> m_disk_points;
  std::vector<std::array<double, 3>> m_probe_points;
  std::vector<double> m_probe_depths_over_r;
  std::vector<std::array<double, 3>> m_line_points;

  // Statistics of the steps run so far (report()).
  long long m_steps_run = 0;
  std::vector<double> m_wall;  // slowest rank's wall time per timed step
  double m_timed_wall = 0.0;   // this rank's, summed over the timed steps
  std::vector<double> m_disk_v;
  std::vector<std::vector<double>> m_probe_v;
  double m_cfl_seen = 0.0;
  std::array<double, 3> m_cfl_seen_at{};  // where, and when (step start)
  double m_cfl_seen_t = 0.0;
  long long m_cycles = 0, m_substeps_total = 0;
  double m_worst_residual = 0.0;
  std::vector<std::array<double, 3>> m_line_sum;
  long long m_line_count = 0;
  bool m_finished = false;
};

}  // namespace pilcfd::cfd
