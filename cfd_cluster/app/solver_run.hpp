#pragma once
// The standalone solver run: builds the decomposition, grid block, mask,
// flow solver and sources from a CaseConfig and advances it.
//
// The time loop calls its phases in this fixed order every step:
//   1. sources     deposit the source points onto the faces (the coupled
//                  run replaces the prescribed points with RotorSources)
//   2. convection  CFL check (refuse, or substep when asked), then the
//      + projection RK stages, each convection followed by its projection
//   3. sampling    velocity at the query points (disk plane, wake probes)
//   4. output      slices, VTK, airwake frames, checkpoint
// Sources come first because the step integrates their force; sampling
// follows the step so the flight model gets the velocity at t_k+1; output
// last so files show the sampled state.

#include <mpi.h>

#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "app/case_config.hpp"
#include "io/airwake_hdf5.hpp"
#include "numerics/flow_solver.hpp"
#include "parallel/mpi_comm.hpp"
#include "sources/locator.hpp"
#include "sources/source_point.hpp"

namespace pilcfd::cfd {

struct RunOptions {
  long long steps = -1;           // steps to run now (-1: the scenario's)
  std::filesystem::path out_dir;  // overrides cfd.output.dir when set
  bool write_outputs = true;      // slices, VTK, airwake, checkpoints
  int warmup_steps = 0;           // steps left out of the timing statistics
};

class SolverRun {
 public:
  SolverRun(CaseConfig cfg, MPI_Comm world, RunOptions opt);
  ~SolverRun();
  // Collective. Advances and returns the figures (bench and validation).
  nlohmann::json run();
  FlowSolver& solver() { return *m_solver; }
  MpiComm& comm() { return *m_comm; }
  const CaseConfig& config() const { return m_cfg; }

 private:
  class Timer;
  void output(bool last);
  CaseConfig m_cfg;
  RunOptions m_opt;
  std::filesystem::path m_out;
  std::unique_ptr<MpiComm> m_comm;
  std::unique_ptr<Timer> m_timer;
  std::unique_ptr<FlowSolver> m_solver;
  std::unique_ptr<CellLocator> m_locator;
  std::unique_ptr<AirwakeWriter> m_airwake;
  std::vector<SourcePoint> m_sources;
  std::vector<std::array<double, 3>> m_disk_points;
  std::vector<std::array<double, 3>> m_probe_points;
  std::vector<double> m_probe_depths_over_r;
  std::vector<std::array<double, 3>> m_line_points;
};

}  // namespace pilcfd::cfd
