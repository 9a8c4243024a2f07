// Cloud-in-cell deposition on one block: the total force on the air is the
// points' to round-off wherever they are (open air, next to the domain
// boundary, beside and inside a solid); a point moving across a cell face
// changes every face's force continuously; and the momentum equation sees
// it: in a quiescent periodic box (closed: nothing enters or leaves) one
// step gives the fluid the momentum F dt, and each face the velocity
// increment f_face dt / (rho V_face) less the projection's pressure gradient.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "geometry/primitives.hpp"
#include "grid/axis.hpp"
#include "numerics/flow_solver.hpp"
#include "sources/deposit.hpp"
#include "sources/locator.hpp"
#include "test_util.hpp"

using namespace pilcfd::cfd;
namespace t = pilcfd::cfd::test;

namespace {

Block stretched_block() {
  const auto f = stretched_axis(AxisSpec{-30, 30, -10, 10, 1.0, 1.1});
  const auto fz = stretched_axis(AxisSpec{-30, 20, -12, 6, 1.0, 1.1});
  return t::serial_block({f, f, fz}, 3);
}

FlowBoundaries all(BoundaryKind k) {
  FlowBoundaries bc;
  for (auto& s : bc.kind) s = {k, k};
  return bc;
}

// A solid box of 6 x 6 x 6 m about (-5, -5, -4) in the 1 m core: points
// deep inside it have no open face within two cells.
Box solid_box() {
  Box b;
  b.centre_m = {-5.0, -5.0, -4.0};
  b.size_m = {6.0, 6.0, 6.0};
  return b;
}

using FaceKey = std::array<int, 4>;
std::map<FaceKey, double> faces_of(const DepositPlan& p) {
  std::map<FaceKey, double> m;
  for (const FaceForce& f : p.faces) m[{f.c, f.i, f.j, f.k}] += f.f_N;
  return m;
}

}  // namespace

TEST(Deposit, CicConservesTheForceAnywhere) {
  const Block b = stretched_block();
  SerialComm comm;
  FlowSolver s(b, comm, build_mask(b, {solid_box()}), all(BoundaryKind::outflow), FlowSettings{});
  const CellLocator loc(s.block());
  const ForceDeposition dep(s);
  std::mt19937 rng(11);
  std::vector<SourcePoint> pts;
  std::uniform_real_distribution<double> F(-100.0, 100.0);
  auto add = [&](double lo_x, double hi_x, double lo_y, double hi_y, double lo_z, double hi_z, int n) {
    std::uniform_real_distribution<double> X(lo_x, hi_x), Y(lo_y, hi_y), Z(lo_z, hi_z);
    for (int q = 0; q < n; ++q) pts.push_back({{X(rng), Y(rng), Z(rng)}, {F(rng), F(rng), F(rng)}});
  };
  const double e = 1e-9;
  add(-30 + e, 30 - e, -30 + e, 30 - e, -30 + e, 20 - e, 4000);  // anywhere, stretched regions included
  add(-30 + e, -27, -30 + e, 30 - e, -30 + e, 20 - e, 1000);       // the first cells at the x_min boundary
  add(-30 + e, 30 - e, 26, 30 - e, 16, 20 - e, 1000);               // the y_max, z_max edge
  add(-10, 0, -10, 0, -9, 1, 2000);                                 // around and inside the solid
  std::array<double, 3> want{0, 0, 0};
  double scale = 0.0;
  for (const auto& p : pts)
    for (std::size_t c = 0; c < 3; ++c) { want[c] += p.f_N[c]; scale += std::fabs(p.f_N[c]); }
  DepositPlan plan;
  dep.plan(pts, loc, plan);
  apply_deposit(plan, s);
  EXPECT_EQ(plan.points_here, static_cast<long long>(pts.size()));
  EXPECT_GT(plan.points_moved, 0);   // just inside the solid
  EXPECT_GT(plan.points_dropped, 0);  // deep inside the solid
  const auto got = applied_force_N(s);
  for (std::size_t c = 0; c < 3; ++c)
    EXPECT_NEAR(got[c], want[c] - plan.dropped_N[c], 1e-12 * scale) << "component " << c;
  // Every face that took force is open air the momentum equation updates.
  for (const FaceForce& f : plan.faces) ASSERT_TRUE(s.active(f.c, f.i, f.j, f.k)) << f.c << " " << f.i << " " << f.j << " " << f.k;
  // Without the solid nothing is dropped and the total is exact.
  FlowSolver open(b, comm, MaskField(b.nx(), b.ny(), b.nz(), 3), all(BoundaryKind::no_slip), FlowSettings{});
  const ForceDeposition dep_open(open);
  dep_open.plan(pts, loc, plan);
  apply_deposit(plan, open);
  EXPECT_EQ(plan.points_dropped, 0);
  EXPECT_EQ(plan.points_moved, 0);
  const auto got_open = applied_force_N(open);
  for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(got_open[c], want[c], 1e-12 * scale) << "component " << c;
}

TEST(Deposit, FaceForcesChangeContinuouslyAsAPointCrossesFaces) {
  const Block b = stretched_block();
  SerialComm comm;
  FlowSolver s(b, comm, build_mask(b, {solid_box()}), all(BoundaryKind::outflow), FlowSettings{});
  const CellLocator loc(s.block());
  const ForceDeposition dep(s);
  const std::array<double, 3> F{30.0, -40.0, 120.0};
  const double Fmag = std::sqrt(30.0 * 30.0 + 40.0 * 40.0 + 120.0 * 120.0);
  // Paths of 4 m along x, y and z: in the core, through the stretched
  // region, along the domain boundary (x_min side) and past the solid's face
  // (x = -1). Each crosses several faces and centre planes.
  // (x = -1; the path ends 0.3 m inside the solid cell, where the stencil
  // still has open nodes).
  struct Path { std::array<double, 3> start; int axis; double len; };
  for (const Path& path : {Path{{0.3, 0.2, 0.1}, 0, 4.0}, Path{{0.3, 0.2, 0.1}, 1, 4.0}, Path{{0.3, 0.2, 0.1}, 2, 4.0},
                           Path{{15.2, 18.7, 9.3}, 0, 4.0}, Path{{-29.6, 5.3, -4.1}, 1, 4.0},
                           Path{{-11.3, -5.1, -4.2}, 0, 4.0}}) {
    const int steps = 8000;
    const double len = path.len, delta = len / steps;
    std::map<FaceKey, double> prev;
    double worst = 0.0;
    DepositPlan plan;
    for (int q = 0; q <= steps; ++q) {
      std::array<double, 3> x = path.start;
      x[static_cast<std::size_t>(path.axis)] += q * delta;
      const SourcePoint p{x, F};
      dep.plan(std::span<const SourcePoint>(&p, 1), loc, plan);
      const auto now = faces_of(plan);
      if (q > 0) {
        for (const auto& [key, f] : now) worst = std::max(worst, std::fabs(f - (prev.count(key) ? prev.at(key) : 0.0)));
        for (const auto& [key, f] : prev)
          if (!now.count(key)) worst = std::max(worst, std::fabs(f));
      }
      prev = now;
    }
    // The trilinear weight changes at most by delta / h per step (h >= 1 m
    // here); nearest-cell deposition would move half of a component at once.
    std::printf("path from (%.1f, %.1f, %.1f) along %d: largest change of a face force per %.1e m step %.3e N (|F| %.1f N)\n",
                path.start[0], path.start[1], path.start[2], path.axis, delta, worst, Fmag);
    EXPECT_LT(worst, 2.0 * delta * Fmag) << "a face force jumped";
    EXPECT_GT(worst, 0.1 * delta * 30.0);  // and it does move
  }
}

TEST(Deposit, MomentumEquationSeesTheDepositedForce) {
  // Quiescent periodic box on a stretched grid, inviscid: after one step
  // from rest the fluid's momentum is F dt (the projection's pressure
  // gradient sums to zero over a periodic box), and on every face
  // u + (2/3) dt grad p = dt f_face / (rho V_face): the RK3 stages integrate
  // the force exactly (nu = 0; convection of the stages' velocity is of
  // second order in the force, 1e-10 of it at these forces), the
  // final-stage projection subtracts b_3 dt grad p with b_3 = 2/3.
  const int n = 24;
  const Block b = t::serial_block({t::smooth_stretched_faces(0, 12, n, 0.3), t::uniform_faces(-6, 6, n),
                                   t::smooth_stretched_faces(-5, 7, n, -0.2)}, 3);
  SerialComm comm({true, true, true});
  FlowSettings fs;
  fs.nu_m2ps = 0.0;
  fs.density_kgpm3 = 1.2;
  fs.poisson_rel_tol = 1e-10;
  fs.poisson_max_cycles = 200;
  FlowSolver s(b, comm, MaskField(n, n, n, 3), all(BoundaryKind::periodic), fs);
  const CellLocator loc(s.block());
  const ForceDeposition dep(s);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> X(2.0, 10.0), Y(-4.0, 4.0), Z(-3.0, 5.0), F(-1e-6, 1e-6);
  std::vector<SourcePoint> pts;
  std::array<double, 3> total{0, 0, 0}, magnitude{0, 0, 0};
  for (int q = 0; q < 40; ++q) {
    pts.push_back({{X(rng), Y(rng), Z(rng)}, {F(rng), F(rng), F(rng)}});
    for (std::size_t c = 0; c < 3; ++c) { total[c] += pts.back().f_N[c]; magnitude[c] += std::fabs(pts.back().f_N[c]); }
  }
  DepositPlan plan;
  dep.plan(pts, loc, plan);
  apply_deposit(plan, s);
  const double dt = 0.01, rho = fs.density_kgpm3;
  s.step(dt);
  const auto& ax = s.block().axis;
  double worst = 0.0, scale = 0.0;
  for (int c = 0; c < 3; ++c) {
    double momentum = 0.0;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int idx[3] = {i, j, k};
          double V = 1.0;
          for (int d = 0; d < 3; ++d)
            V *= d == c ? ax[static_cast<std::size_t>(d)].centre_distance(idx[d]) : ax[static_cast<std::size_t>(d)].width(idx[d]);
          const double u = s.velocity(c)(i, j, k);
          momentum += rho * V * u;
          int m[3] = {i, j, k};
          m[c] -= 1;
          const double grad_p = (s.pressure()(i, j, k) - s.pressure()(m[0], m[1], m[2])) / ax[static_cast<std::size_t>(c)].centre_distance(idx[c]);
          const double want = dt * s.force(c)(i, j, k) / (rho * V);
          worst = std::max(worst, std::fabs(u + (2.0 / 3.0) * dt * grad_p - want));
          scale = std::max(scale, std::fabs(want));
        }
    std::printf("component %d: momentum after one step %.12e N s, F dt %.12e N s\n", c, momentum, total[static_cast<std::size_t>(c)] * dt);
    // To the round-off of the stored velocity (float in the solver).
    const double rel = sizeof(FlowSolver::Real) == 4 ? 1e-6 : 1e-10;
    EXPECT_NEAR(momentum, total[static_cast<std::size_t>(c)] * dt, rel * magnitude[static_cast<std::size_t>(c)] * dt);
  }
  std::printf("face increment against f dt / (rho V): worst %.3e of %.3e m/s\n", worst, scale);
  EXPECT_GT(scale, 1e-10);
  EXPECT_LT(worst, (sizeof(FlowSolver::Real) == 4 ? 1e-6 : 1e-8) * scale);
}
