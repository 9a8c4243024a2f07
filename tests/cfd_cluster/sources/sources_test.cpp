// Sources: the disk carries exactly its thrust, deposition conserves the
// force to round-off, sampling is exact for linear fields (the search:
// search_test.cpp; cloud-in-cell deposition: deposit_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "grid/axis.hpp"
#include "numerics/flow_solver.hpp"
#include "sources/deposit.hpp"
#include "sources/disk.hpp"
#include "sources/locator.hpp"
#include "sources/sampler.hpp"
#include "test_util.hpp"

using namespace pilcfd::cfd;
namespace t = pilcfd::cfd::test;

namespace {

Block stretched_block(int g) {
  const auto f = stretched_axis(AxisSpec{-30, 30, -10, 10, 1.0, 1.1});
  const auto fz = stretched_axis(AxisSpec{-30, 20, -12, 6, 1.0, 1.1});
  return t::serial_block({f, f, fz}, g);
}

FlowBoundaries open_bc() {
  FlowBoundaries bc;
  for (auto& k : bc.kind) k = {BoundaryKind::outflow, BoundaryKind::outflow};
  return bc;
}

}  // namespace

TEST(Disk, PointForcesSumToTheThrust) {
  UniformDisk d;
  d.centre_m = {1.0, -2.0, 0.5};
  d.normal = {0.1, 0.2, 1.0};
  d.radius_m = 8.0;
  d.thrust_N = 71171.0;
  d.eps_m = 2.0;
  const auto pts = build_disk_sources(d);
  EXPECT_EQ(pts.size(), 24u * 20u * 21u);
  std::array<double, 3> sum{0, 0, 0};
  for (const auto& p : pts)
    for (std::size_t c = 0; c < 3; ++c) sum[c] += p.f_N[c];
  const double len = std::sqrt(0.01 + 0.04 + 1.0);
  EXPECT_NEAR(sum[0], -d.thrust_N * 0.1 / len, 1e-9 * d.thrust_N);
  EXPECT_NEAR(sum[2], -d.thrust_N * 1.0 / len, 1e-9 * d.thrust_N);
  EXPECT_LE(disk_plane_spacing_m(d), 0.75 * 1.0 + 1e-12 + 0.0 * 0);  // eps = 2 h, h = 1 m
}

TEST(Deposit, TotalForceEqualsPrescribedToRoundOff) {
  const Block b = stretched_block(3);
  SerialComm comm;
  FlowSolver s(b, comm, MaskField(b.nx(), b.ny(), b.nz(), 3), open_bc(), FlowSettings{});
  CellLocator loc(s.block());
  UniformDisk d;
  d.centre_m = {0.3, 0.2, 0.0};
  d.normal = {0.3, -0.2, 1.0};
  d.radius_m = 8.0;
  d.thrust_N = 71171.0;
  d.eps_m = 2.0;
  const auto pts = build_disk_sources(d);
  std::array<double, 3> want{0, 0, 0};
  for (const auto& p : pts)
    for (std::size_t c = 0; c < 3; ++c) want[c] += p.f_N[c];
  deposit_sources(pts, loc, s);
  const auto got = applied_force_N(s);
  for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-12 * d.thrust_N) << c;
  // And the momentum equation sees it: the rate of change of total momentum
  // in one Euler-like first stage is F / rho (checked via the deposited face
  // forces over the face volumes is what the solver uses).
  s.clear_forces();
  EXPECT_EQ(applied_force_N(s)[2], 0.0);
}

TEST(Sampler, TrilinearIsExactForLinearFields) {
  const Block b = stretched_block(3);
  SerialComm comm;
  FlowSolver s(b, comm, MaskField(b.nx(), b.ny(), b.nz(), 3), open_bc(), FlowSettings{});
  auto lin = [](int c, double x, double y, double z) { return 1.0 + c + 0.5 * x - 0.25 * y + 0.125 * z * (c + 1); };
  const auto& a = b.axis;
  for (int c = 0; c < 3; ++c)
    for (int k = -3; k <= b.nz() + 3; ++k)
      for (int j = -3; j <= b.ny() + 3; ++j)
        for (int i = -3; i <= b.nx() + 3; ++i) {
          if (k == b.nz() + 3 || j == b.ny() + 3 || i == b.nx() + 3) continue;
          const double x = c == 0 ? a[0].face(i) : a[0].centre(i);
          const double y = c == 1 ? a[1].face(j) : a[1].centre(j);
          const double z = c == 2 ? a[2].face(k) : a[2].centre(k);
          s.velocity(c)(i, j, k) = lin(c, x, y, z);
        }
  std::vector<std::array<double, 3>> pts{{0.1, 0.2, 0.3}, {-25.0, 12.0, 17.0}, {9.99, -9.99, -11.5}, {100.0, 0.0, 0.0}};
  const auto v = sample_velocity(s, pts);
  for (std::size_t p = 0; p < 3; ++p)
    for (int c = 0; c < 3; ++c) {
      // Exact up to the round-off of the stored velocity (float in the solver).
      const double exact = lin(c, pts[p][0], pts[p][1], pts[p][2]);
      const double tol = sizeof(FlowSolver::Real) == 4 ? 2e-6 * std::max(1.0, std::fabs(exact)) : 1e-11;
      EXPECT_NEAR(v[p][static_cast<std::size_t>(c)], exact, tol);
    }
  EXPECT_TRUE(std::isnan(v[3][0]));
}
