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

}  // namespace pilcfd::cfd
