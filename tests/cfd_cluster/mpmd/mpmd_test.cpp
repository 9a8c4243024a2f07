// The MPMD pattern the CFD bridge uses (coupling.md): `mpiexec -n 1 A : -n N B`,
// the world split by MPI_APPNUM, an intercommunicator between the bridge (app
// 0) and the solver's manager (app 1, rank 0), the manager broadcasting to its
// workers and reducing their results back. Run with 1 + 2 processes.
#include <gtest/gtest.h>
#include <mpi.h>

#include <numeric>
#include <vector>

namespace {

int app_number() {
  int* appnum = nullptr;
  int flag = 0;
  MPI_Comm_get_attr(MPI_COMM_WORLD, MPI_APPNUM, &appnum, &flag);
  return flag ? *appnum : 0;
}

}  // namespace

TEST(Mpmd, WorldSplitsIntoBridgeAndSolver) {
  int world = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &world);
  ASSERT_EQ(world, 3) << "run as: mpiexec -n 1 test : -n 2 test";
  int app = app_number();
  MPI_Comm local;
  MPI_Comm_split(MPI_COMM_WORLD, app, 0, &local);
  int local_size = 0;
  MPI_Comm_size(local, &local_size);
  EXPECT_EQ(local_size, app == 0 ? 1 : 2);
  MPI_Comm_free(&local);
}

TEST(Mpmd, SourcesGoOutThroughTheIntercommunicatorAndResultsComeBack) {
  int app = app_number();
  MPI_Comm local;
  MPI_Comm_split(MPI_COMM_WORLD, app, 0, &local);
  // Leaders: world rank 0 is the bridge; world rank 1 is the solver manager.
  MPI_Comm inter;
  MPI_Intercomm_create(local, 0, MPI_COMM_WORLD, app == 0 ? 1 : 0, 77, &inter);
  constexpr int k_values = 11000 * 6;  // an 11,000-point RotorSources
  std::vector<float> sources(k_values);
  double expected = 0.0;
  for (int i = 0; i < k_values; ++i) {
    sources[static_cast<std::size_t>(i)] = static_cast<float>(i % 97) * 0.25f;
    expected += static_cast<double>(sources[static_cast<std::size_t>(i)]);
  }
  if (app == 0) {
    MPI_Send(sources.data(), k_values, MPI_FLOAT, 0, 1, inter);
    double total = 0.0;
    MPI_Recv(&total, 1, MPI_DOUBLE, 0, 2, inter, MPI_STATUS_IGNORE);
    // Each of the 2 workers summed its half; the manager added them.
    EXPECT_DOUBLE_EQ(total, expected);
  } else {
    int rank = 0;
    MPI_Comm_rank(local, &rank);
    std::vector<float> got(k_values);
    if (rank == 0) {
      MPI_Recv(got.data(), k_values, MPI_FLOAT, 0, 1, inter, MPI_STATUS_IGNORE);
    }
    MPI_Bcast(got.data(), k_values, MPI_FLOAT, 0, local);
    EXPECT_EQ(got, sources);
    int half = k_values / 2;
    double part = 0.0;
    for (int i = rank * half; i < (rank + 1) * half; ++i) {
      part += static_cast<double>(got[static_cast<std::size_t>(i)]);
    }
    double total = 0.0;
    MPI_Reduce(&part, &total, 1, MPI_DOUBLE, MPI_SUM, 0, local);
    if (rank == 0) {
      MPI_Send(&total, 1, MPI_DOUBLE, 0, 2, inter);
    }
  }
  MPI_Comm_free(&inter);
  MPI_Comm_free(&local);
}
