#pragma once
// The solver ranks' side of the coupled loop (docs/cfd_bridge.md,
// "Exchange"). Every rank runs CoupledSolver::run(); rank 0 (the manager)
// also holds the link to the bridge.
//
// Exchange k on every rank, in this order:
//   1. the points of exchange k are here and planned (deposition and
//      sampling stencils: located on the search thread while step k-1 ran);
//   2. post the receive of exchange k+1;
//   3. advance by exchange k's interval with its sources; at every phase of
//      the step the receive of k+1 is progressed (non-blocking MPI), and as
//      soon as this rank's part of k+1 is complete the search thread starts
//      on it;
//   4. sample the velocity at k's query points (end of the step), the
//      manager queues the reply;
//   5. wait (polling with a sleep) until k+1 is complete.
// The manager receives each exchange from the bridge, keeps the sources
// inside the search cylinder, gives each rank whose search region meets
// the cylinder the sources in its region (MPI_Iscatterv; the others get
// none and search nothing) and every rank the queries (MPI_Ibcast). These
// non-blocking collectives run on a duplicate of the solver communicator,
// so they never interleave with the step's own collectives. No rank ever
// waits in a blocking MPI call between exchanges.

#include <mpi.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>

#include "mpmd/links.hpp"
#include "run/solver_run.hpp"
#include "sources/sampler.hpp"

namespace pilcfd::cfd {

struct CouplingOptions {
  SearchOptions search;  // method; bounded (cylinder and rank regions) or every point on every rank
  bool overlap = true;   // search on its own thread while the step runs
  std::chrono::microseconds poll_sleep{200};
};

class CoupledSolver {
 public:
  // `link`: the manager's link to the bridge on rank 0, null on the others.
  CoupledSolver(SolverRun& run, std::unique_ptr<ManagerLink> link, CouplingOptions opt);
  ~CoupledSolver();
  CoupledSolver(const CoupledSolver&) = delete;
  CoupledSolver& operator=(const CoupledSolver&) = delete;
  // Collective over the solver ranks: exchanges until the stop exchange,
  // then finish() and the final report to the bridge.
  void run();

 private:
  struct Impl;
  std::unique_ptr<Impl> m;
};

}  // namespace pilcfd::cfd
