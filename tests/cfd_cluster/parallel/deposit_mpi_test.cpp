// Cloud-in-cell deposition on 2 MPI ranks (run through mpiexec -n 2): the
// force on the air equals the points' to round-off for points anywhere,
// near the domain boundary, around a solid that straddles the block
// interface and on the interface itself; the faces both blocks update get
// the same force on both sides; and the decomposed deposition equals the
// one-block deposition face by face.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <random>

#include "geometry/primitives.hpp"
#include "grid/axis.hpp"
#include "parallel/mpi_comm.hpp"
#include "sources/deposit.hpp"

using namespace pilcfd::cfd;

namespace {

struct Grid {
  std::array<std::vector<double>, 3> faces;
  std::vector<Primitive> solids;
  FlowBoundaries bc;
};

Grid make_setup() {
  Grid s;
  s.faces[0] = stretched_axis(AxisSpec{-20, 20, -8, 8, 1.0, 1.1});
  s.faces[1] = stretched_axis(AxisSpec{-14, 14, -6, 6, 1.0, 1.1});
  s.faces[2] = stretched_axis(AxisSpec{-25, 25, -10, 10, 1.0, 1.1});
  Box b;  // across the middle of every axis, so across the block interface
  b.centre_m = {1.3, -0.4, 0.2};
  b.size_m = {5.0, 4.0, 6.0};
  s.solids.push_back(b);
  for (auto& k : s.bc.kind) k = {BoundaryKind::outflow, BoundaryKind::outflow};
  return s;
}

struct Solver {
  MpiComm comm;
  FlowSolver flow;
  Solver(const Grid& s, MPI_Comm world)
      : comm(world, {static_cast<int>(s.faces[0].size()) - 1, static_cast<int>(s.faces[1].size()) - 1,
                     static_cast<int>(s.faces[2].size()) - 1},
             {false, false, false}),
        flow(make_block(s.faces, comm.offset(), comm.local_n(), FlowSolver::kGhost), comm,
             build_mask(make_block(s.faces, comm.offset(), comm.local_n(), FlowSolver::kGhost), s.solids), s.bc,
             FlowSettings{}) {}
};

void points_everywhere(const Grid& s, const MpiComm& two, std::vector<SourcePoint>& pts) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> F(-50.0, 50.0);
  auto add = [&](std::array<double, 3> lo, std::array<double, 3> hi, int n) {
    std::array<std::uniform_real_distribution<double>, 3> X;
    for (std::size_t d = 0; d < 3; ++d) X[d] = std::uniform_real_distribution<double>(lo[d], hi[d]);
    for (int q = 0; q < n; ++q) pts.push_back({{X[0](rng), X[1](rng), X[2](rng)}, {F(rng), F(rng), F(rng)}});
  };
  const double e = 1e-9;
  std::array<double, 3> lo{}, hi{};
  for (std::size_t d = 0; d < 3; ++d) { lo[d] = s.faces[d].front() + e; hi[d] = s.faces[d].back() - e; }
  add(lo, hi, 3000);
  add({lo[0], lo[1], lo[2]}, {lo[0] + 2.0, hi[1], hi[2]}, 500);      // at the x_min boundary
  add({-3.0, -4.0, -4.0}, {5.0, 3.0, 5.0}, 1500);                      // around and inside the solid
  // Two cells either side of the block interface (the split axis).
  const auto dims = two.dims();
  for (std::size_t d = 0; d < 3; ++d)
    if (dims[d] == 2) {
      const int interface = split_range(static_cast<int>(s.faces[d].size()) - 1, 2, 1)[0];
      ASSERT_TRUE(two.offset()[d] == 0 || two.offset()[d] == interface);
      const double x = s.faces[d][static_cast<std::size_t>(interface)];
      std::array<double, 3> a = lo, b = hi;
      a[d] = x - 2.0;
      b[d] = x + 2.0;
      add(a, b, 2000);
    }
}

// Every face of the global grid, component-major.
struct GlobalFaces {
  std::array<int, 3> n{};
  explicit GlobalFaces(const Grid& s) {
    for (std::size_t d = 0; d < 3; ++d) n[d] = static_cast<int>(s.faces[d].size()) - 1;
  }
  std::size_t size() const { return 3 * static_cast<std::size_t>(n[0] + 1) * (n[1] + 1) * (n[2] + 1); }
  std::size_t at(int c, int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(n[0] + 1) *
                                             (static_cast<std::size_t>(j) + static_cast<std::size_t>(n[1] + 1) *
                                                                                 (static_cast<std::size_t>(k) + static_cast<std::size_t>(n[2] + 1) * static_cast<std::size_t>(c)));
  }
};

}  // namespace

TEST(CicMpi, TwoRanksConserveTheForceAndMatchOneBlock) {
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 2) << "run with mpiexec -n 2";
  const Grid setup = make_setup();
  Solver two(setup, MPI_COMM_WORLD);
  ASSERT_EQ(two.comm.size(), 2);
  std::vector<SourcePoint> pts;
  points_everywhere(setup, two.comm, pts);
  std::array<double, 3> want{0, 0, 0};
  double scale = 0.0;
  for (const auto& p : pts)
    for (std::size_t c = 0; c < 3; ++c) { want[c] += p.f_N[c]; scale += std::fabs(p.f_N[c]); }

  const CellLocator loc(two.flow.block());
  const ForceDeposition dep(two.flow);
  DepositPlan plan;
  dep.plan(pts, loc, plan);
  apply_deposit(plan, two.flow);
  const auto got = applied_force_N(two.flow);
  std::array<double, 3> dropped = plan.dropped_N;
  MPI_Allreduce(MPI_IN_PLACE, dropped.data(), 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  long long counts[3] = {plan.points_here, plan.points_moved, plan.points_dropped};
  MPI_Allreduce(MPI_IN_PLACE, counts, 3, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(counts[0], static_cast<long long>(pts.size()));  // each point owned once
  EXPECT_GT(counts[1], 0);
  EXPECT_GT(counts[2], 0);
  for (std::size_t c = 0; c < 3; ++c)
    EXPECT_NEAR(got[c], want[c] - dropped[c], 1e-12 * scale) << "component " << c;

  // Every face either rank updates, on the global grid: the faces both
  // update carry the same force on both sides.
  const GlobalFaces G(setup);
  std::vector<double> lo(G.size(), 1e300), hi(G.size(), -1e300), sum(G.size(), 0.0);
  const Block& b = two.flow.block();
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k <= b.nz(); ++k)
      for (int j = 0; j <= b.ny(); ++j)
        for (int i = 0; i <= b.nx(); ++i) {
          const std::array<int, 3> n{i, j, k};
          if (!dep.here(c, n) || !two.flow.active(c, i, j, k)) continue;
          const double f = two.flow.force(c)(i, j, k);
          const std::size_t g = G.at(c, i + b.axis[0].offset, j + b.axis[1].offset, k + b.axis[2].offset);
          lo[g] = std::min(lo[g], f);
          hi[g] = std::max(hi[g], f);
          // Owned faces only in the sum (face n of a low block is its neighbour's face 0).
          if (n[static_cast<std::size_t>(c)] < b.axis[static_cast<std::size_t>(c)].n || two.comm.physical_boundary(c, 1)) sum[g] += f;
        }
  MPI_Allreduce(MPI_IN_PLACE, lo.data(), static_cast<int>(lo.size()), MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, hi.data(), static_cast<int>(hi.size()), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, sum.data(), static_cast<int>(sum.size()), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  double fmax = 0.0, shared_diff = 0.0;
  for (std::size_t g = 0; g < G.size(); ++g)
    if (hi[g] >= lo[g]) {
      fmax = std::max(fmax, std::fabs(hi[g]));
      shared_diff = std::max(shared_diff, hi[g] - lo[g]);
    }
  EXPECT_GT(fmax, 1.0);
  EXPECT_LE(shared_diff, 1e-13 * fmax) << "a face both blocks update got two different forces";

  // One block on rank 0: the same force on every face.
  MPI_Comm self;
  MPI_Comm_split(MPI_COMM_WORLD, rank, 0, &self);
  if (rank == 0) {
    Solver one(setup, self);
    const CellLocator loc1(one.flow.block());
    const ForceDeposition dep1(one.flow);
    DepositPlan plan1;
    dep1.plan(pts, loc1, plan1);
    apply_deposit(plan1, one.flow);
    double diff = 0.0;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k <= G.n[2]; ++k)
        for (int j = 0; j <= G.n[1]; ++j)
          for (int i = 0; i <= G.n[0]; ++i) {
            const double f1 = one.flow.active(c, i, j, k) ? one.flow.force(c)(i, j, k) : 0.0;
            diff = std::max(diff, std::fabs(f1 - sum[G.at(c, i, j, k)]));
          }
    std::printf("2 ranks against 1 block: largest face-force difference %.3e N of %.3e N\n", diff, fmax);
    EXPECT_LE(diff, 1e-13 * fmax);
  }
  MPI_Comm_free(&self);
}
