#pragma once
// The MPMD job of a coupled run: `mpirun -np 1 pilcfd-cfd-bridge ... : -np N
// pilcfd-cfd-solver ...`. Both programs call join_mpmd() right after
// MPI_Init_thread (the calls are collective over MPI_COMM_WORLD): the world
// is split by MPI_APPNUM, and when it holds two applications an
// intercommunicator links the first rank of each (the bridge and the
// solver's manager). Run alone (`mpiexec -n N pilcfd-cfd-solver`) the
// solver gets its world back and no intercommunicator.

#include <mpi.h>

namespace pilcfd::cfd {

struct MpmdWorld {
  MPI_Comm local = MPI_COMM_NULL;  // this application's ranks
  MPI_Comm inter = MPI_COMM_NULL;  // to the other application (none when alone)
  int app = 0;                     // MPI_APPNUM
  int apps = 1;
  bool coupled() const { return inter != MPI_COMM_NULL; }
};

MpmdWorld join_mpmd(MPI_Comm world);
void leave_mpmd(MpmdWorld& w);

// Open MPI, in a job with more processes than cores (mpirun
// --oversubscribe), yields the core (sched_yield) in every progress call
// that finds nothing to do: right for a process spinning in a blocking
// call, a context switch for nothing in one that polls non-blocking
// requests between sleeps, as the bridge does. While this lives, such
// progress calls do not yield (Open MPI's opal_progress_set_yield_when_idle,
// looked up at run time); the setting before it comes back at its end.
// Another MPI, or an Open MPI without the call: nothing changes (active()
// is false).
class NoYieldWhenIdle {
 public:
  NoYieldWhenIdle();
  ~NoYieldWhenIdle();
  NoYieldWhenIdle(const NoYieldWhenIdle&) = delete;
  NoYieldWhenIdle& operator=(const NoYieldWhenIdle&) = delete;
  bool active() const { return m_set != nullptr; }
  // Whether progress calls yielded before.
  bool yielded_before() const { return m_before; }

 private:
  bool (*m_set)(bool) = nullptr;
  bool m_before = false;
};

}  // namespace pilcfd::cfd
