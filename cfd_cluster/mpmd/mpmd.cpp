#include "mpmd/mpmd.hpp"

#include <dlfcn.h>

#include <stdexcept>
#include <vector>

namespace pilcfd::cfd {

MpmdWorld join_mpmd(MPI_Comm world) {
  MpmdWorld w;
  int* appnum = nullptr;
  int flag = 0;
  MPI_Comm_get_attr(world, MPI_APPNUM, &appnum, &flag);
  w.app = flag ? *appnum : 0;
  int rank = 0, size = 0;
  MPI_Comm_rank(world, &rank);
  MPI_Comm_size(world, &size);
  std::vector<int> apps(static_cast<std::size_t>(size));
  MPI_Allgather(&w.app, 1, MPI_INT, apps.data(), 1, MPI_INT, world);
  int peer_leader = -1;
  for (int r = 0; r < size; ++r) {
    const int a = apps[static_cast<std::size_t>(r)];
    w.apps = std::max(w.apps, a + 1);
    if (a != w.app && peer_leader < 0) peer_leader = r;
  }
  if (w.apps > 2) throw std::runtime_error("the MPMD job holds " + std::to_string(w.apps) + " applications; a coupled run has two (bridge : solver)");
  MPI_Comm_split(world, w.app, rank, &w.local);
  if (peer_leader >= 0) MPI_Intercomm_create(w.local, 0, world, peer_leader, 77, &w.inter);
  return w;
}

NoYieldWhenIdle::NoYieldWhenIdle() {
  // Open MPI's OPAL call (opal/runtime/opal_progress.h); dlsym, so that the
  // bridge builds and runs on any MPI.
  if (void* f = dlsym(RTLD_DEFAULT, "opal_progress_set_yield_when_idle")) {
    m_set = reinterpret_cast<bool (*)(bool)>(f);
    m_before = m_set(false);
  }
}

NoYieldWhenIdle::~NoYieldWhenIdle() {
  if (m_set) m_set(m_before);
}

void leave_mpmd(MpmdWorld& w) {
  if (w.inter != MPI_COMM_NULL) MPI_Comm_free(&w.inter);
  if (w.local != MPI_COMM_NULL) MPI_Comm_free(&w.local);
}

}  // namespace pilcfd::cfd
