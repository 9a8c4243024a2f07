// The MPMD pattern the CFD bridge uses (docs/cfd_bridge.md, "Processes"):
// `mpiexec -n 1 A : -n N B`, the world split by MPI_APPNUM, an
// intercommunicator between the bridge (app 0) and the solver's manager (app
// 1, rank 0), the manager broadcasting to its workers and reducing their
// results back; then the same through the project's own code
// (cfd_cluster/mpmd/: join_mpmd, BridgeLink and the manager's
// intercommunicator link carrying an exchange, its reply, the stop and the
// final report). Run with 1 + 2 processes.
#include <gtest/gtest.h>
#include <mpi.h>

#include <chrono>
#include <numeric>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "mpmd/links.hpp"
#include "mpmd/mpmd.hpp"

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

TEST(Mpmd, JoinMpmdAndItsLinksCarryAnExchangeItsReplyAndTheFinalReport) {
  using namespace pilcfd::cfd;
  MpmdWorld w = join_mpmd(MPI_COMM_WORLD);
  EXPECT_EQ(w.apps, 2);
  EXPECT_EQ(w.app, app_number());
  ASSERT_TRUE(w.coupled());
  int local_size = 0, local_rank = 0;
  MPI_Comm_size(w.local, &local_size);
  MPI_Comm_rank(w.local, &local_rank);
  EXPECT_EQ(local_size, w.app == 0 ? 1 : 2);

  Exchange x;
  x.sequence = 7;
  x.sim_time_ns = 280'000'000;
  x.advance_ns = 40'000'000;
  x.aircraft_id = 3;
  x.cylinder.hub_m = {1.0, 2.0, 3.0};
  x.cylinder.radius_m = 9.5;
  x.cylinder.half_height_m = 1.25;
  x.sources = {{{1.0, 2.0, 3.1}, {0.0, 0.0, -1.0 / 3.0}}, {{1.5, 2.0, 2.9}, {1e-300, -0.0, 7.0}}};
  x.queries = {{0.1, 0.2, 0.3}, {-4.0, 5.0, 6.0}, {7.0, 8.0, 9.0}};
  const std::vector<std::array<double, 3>> velocity = {{1.0, -2.0, 0.1}, {0.0, 0.0, 0.0}, {3.0, 1.0 / 7.0, -9.0}};
  // Every call is non-blocking: poll with a sleep, at most 20 s.
  auto until = [](auto&& done) {
    const auto limit = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!done()) {
      if (std::chrono::steady_clock::now() > limit) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
  };
  if (w.app == 0) {
    BridgeLink bridge(w.inter);
    bridge.send(x);
    EXPECT_EQ(bridge.in_flight(), 1u);
    std::optional<Reply> r;
    ASSERT_TRUE(until([&] { return (r = bridge.poll()).has_value(); }));
    EXPECT_EQ(bridge.in_flight(), 0u);
    EXPECT_EQ(r->sequence, 7u);
    EXPECT_EQ(r->status, ReplyStatus::degraded);
    EXPECT_EQ(r->cfd_time_ns, 320'000'000);
    EXPECT_EQ(r->steps, 1);
    EXPECT_EQ(r->reason, "one query point outside");
    EXPECT_EQ(r->velocity_mps, velocity);
    Exchange stop;
    stop.kind = ExchangeKind::stop;
    bridge.send(stop);
    std::optional<std::string> final_report;
    ASSERT_TRUE(until([&] { return (final_report = bridge.poll_final()).has_value(); }));
    EXPECT_EQ(*final_report, "{\"exchanges\": 1}");
    EXPECT_TRUE(until([&] { return bridge.sends_done(); }));
  } else if (local_rank == 0) {
    auto manager = make_intercomm_link(w.inter);
    EXPECT_TRUE(manager->poll_in_step());
    manager->post();
    Exchange got;
    ASSERT_TRUE(until([&] { return manager->poll(got); }));
    EXPECT_EQ(got.kind, ExchangeKind::advance);
    EXPECT_EQ(got.sequence, x.sequence);
    EXPECT_EQ(got.sim_time_ns, x.sim_time_ns);
    EXPECT_EQ(got.advance_ns, x.advance_ns);
    EXPECT_EQ(got.aircraft_id, x.aircraft_id);
    EXPECT_EQ(got.cylinder.hub_m, x.cylinder.hub_m);
    EXPECT_EQ(got.cylinder.radius_m, x.cylinder.radius_m);
    ASSERT_EQ(got.sources.size(), x.sources.size());
    for (std::size_t i = 0; i < x.sources.size(); ++i) {
      EXPECT_EQ(got.sources[i].x_m, x.sources[i].x_m) << i;
      EXPECT_EQ(got.sources[i].f_N, x.sources[i].f_N) << i;
    }
    EXPECT_EQ(got.queries, x.queries);
    Reply r;
    r.sequence = got.sequence;
    r.status = ReplyStatus::degraded;
    r.cfd_time_ns = got.sim_time_ns + got.advance_ns;
    r.steps = 1;
    r.reason = "one query point outside";
    r.velocity_mps = velocity;
    manager->send(r);
    manager->post();
    Exchange stop;
    ASSERT_TRUE(until([&] { return manager->poll(stop); }));
    EXPECT_EQ(stop.kind, ExchangeKind::stop);
    manager->send_final("{\"exchanges\": 1}");
    EXPECT_TRUE(until([&] { return manager->sent(); }));
  }
  leave_mpmd(w);
}
