// Poisson multigrid: second order on a manufactured solution on a stretched
// grid, mesh-independent convergence, singular (all-Neumann) case with
// blocked cells, direct coarsest-level solve against the CG one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "numerics/poisson_mg.hpp"
#include "test_util.hpp"

using namespace pilcfd::cfd;
namespace t = pilcfd::cfd::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

// p = cos(pi x) sin(pi y) sin(pi z) on [0,1]^3: Neumann in x, Dirichlet
// (p = 0) in y and z. Returns the max error of the discrete solution.
double manufactured_error(int n, int* cycles, bool krylov) {
  const auto fx = t::smooth_stretched_faces(0, 1, n, 0.4);
  const auto fy = t::smooth_stretched_faces(0, 1, n, -0.3);
  const auto fz = t::uniform_faces(0, 1, n);
  const Block b = t::serial_block({fx, fy, fz}, 1);
  MaskField mask(n, n, n, 1);
  SerialComm comm;
  std::array<std::array<PressureBc, 2>, 3> bc{};
  bc[0] = {PressureBc::neumann, PressureBc::neumann};
  bc[1] = {PressureBc::dirichlet, PressureBc::dirichlet};
  bc[2] = {PressureBc::dirichlet, PressureBc::dirichlet};
  MgSettings ms;
  ms.krylov = krylov;
  MultigridPoisson mg(b, mask, bc, comm, ms);
  Field3 p(n, n, n, 1), rhs(n, n, n, 1);
  const auto& a = b.axis;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        // Cell integral of lap p = flux of grad p through the faces (exact).
        const double x0 = a[0].face(i), x1 = a[0].face(i + 1), y0 = a[1].face(j), y1 = a[1].face(j + 1), z0 = a[2].face(k),
                     z1 = a[2].face(k + 1);
        // Integrals of the separable factors over the cell.
        const double Ic = (std::sin(kPi * x1) - std::sin(kPi * x0)) / kPi;      // int cos(pi x)
        const double Is_y = (std::cos(kPi * y0) - std::cos(kPi * y1)) / kPi;    // int sin(pi y)
        const double Is_z = (std::cos(kPi * z0) - std::cos(kPi * z1)) / kPi;
        const double dpx = -kPi * (std::sin(kPi * x1) - std::sin(kPi * x0));    // [dp/dx]_x0^x1 / (sin sin)
        const double dpy = kPi * (std::cos(kPi * y1) - std::cos(kPi * y0));
        const double dpz = kPi * (std::cos(kPi * z1) - std::cos(kPi * z0));
        rhs(i, j, k) = dpx * Is_y * Is_z + Ic * dpy * Is_z + Ic * Is_y * dpz;
      }
  const auto r = mg.solve(p, rhs, 1e-11, 60);
  *cycles = r.cycles;
  EXPECT_LE(r.rel_residual, 1e-11);
  double err = 0.0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double ex = std::cos(kPi * a[0].centre(i)) * std::sin(kPi * a[1].centre(j)) * std::sin(kPi * a[2].centre(k));
        err = std::max(err, std::fabs(p(i, j, k) - ex));
      }
  return err;
}

}  // namespace

// Both outer iterations: flexible CG around the V-cycle (default) and the
// V-cycle alone; CG never needs more cycles.
TEST(PoissonMultigrid, SecondOrderOnStretchedGrid) {
  int cycles32[2] = {0, 0};
  for (const bool krylov : {true, false}) {
    int c16 = 0, c32 = 0;
    const double e16 = manufactured_error(16, &c16, krylov);
    const double e32 = manufactured_error(32, &c32, krylov);
    const double order = std::log2(e16 / e32);
    std::printf("manufactured (%s): err16 %.3e err32 %.3e order %.2f cycles %d %d\n", krylov ? "fcg" : "vcycle", e16, e32,
                order, c16, c32);
    EXPECT_GT(order, 1.8);
    EXPECT_LT(e32, 5e-3);
    // Multigrid: cycle count does not grow with the grid.
    EXPECT_LE(c32, c16 + 3);
    EXPECT_LE(c32, 25);
    cycles32[krylov ? 0 : 1] = c32;
  }
  EXPECT_LE(cycles32[0], cycles32[1]);
}

TEST(PoissonMultigrid, SingularNeumannWithBlockedCellsConverges) {
  const int n = 16;
  const Block b = t::serial_block({t::uniform_faces(0, 1, n), t::uniform_faces(0, 2, n), t::smooth_stretched_faces(0, 1, n, 0.3)}, 1);
  MaskField mask(n, n, n, 1);
  for (int k = 0; k < 6; ++k)
    for (int j = 4; j < 9; ++j)
      for (int i = 5; i < 10; ++i) mask(i, j, k) = kSolidNoSlip;
  SerialComm comm;
  std::array<std::array<PressureBc, 2>, 3> bc{};
  for (auto& s : bc) s = {PressureBc::neumann, PressureBc::neumann};
  for (const bool krylov : {true, false}) {
    MgSettings ms;
    ms.krylov = krylov;
    MultigridPoisson mg(b, mask, bc, comm, ms);
    EXPECT_TRUE(mg.singular());
    Field3 p(n, n, n, 1), rhs(n, n, n, 1);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) rhs(i, j, k) = mask(i, j, k) == kFluid ? std::sin(1.0 * i + 2.0 * j) + 0.1 * k : 0.0;
    const auto r = mg.solve(p, rhs, 1e-10, 60);
    EXPECT_LE(r.rel_residual, 1e-10) << (krylov ? "fcg" : "vcycle");
    EXPECT_LE(r.cycles, 40) << (krylov ? "fcg" : "vcycle");
  }
}

// The coarsest level solved directly (sparse Cholesky) and by Jacobi-CG give
// the same solution, with blocked cells that make whole coarse cells solid, a
// periodic axis and Dirichlet faces; the direct solve needs no more cycles.
TEST(PoissonMultigrid, DirectCoarseSolveMatchesCg) {
  const int n = 24;
  const Block b = t::serial_block({t::uniform_faces(0, 3, n), t::smooth_stretched_faces(0, 1, n, 0.3), t::uniform_faces(0, 1, n)}, 1);
  MaskField mask(n, n, n, 1);
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 16; ++i) mask(i, j, k) = kSolidNoSlip;
  SerialComm comm({true, false, false});
  std::array<std::array<PressureBc, 2>, 3> bc{};
  bc[0] = {PressureBc::periodic, PressureBc::periodic};
  bc[1] = {PressureBc::neumann, PressureBc::dirichlet};
  bc[2] = {PressureBc::dirichlet, PressureBc::neumann};
  Field3 rhs(n, n, n, 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) rhs(i, j, k) = mask(i, j, k) == kFluid ? std::sin(0.7 * i + 1.3 * j) + 0.05 * k : 0.0;
  Field3 p[2] = {Field3(n, n, n, 1), Field3(n, n, n, 1)};
  int cycles[2] = {0, 0};
  for (int direct = 0; direct < 2; ++direct) {
    MgSettings ms;
    ms.coarse_direct = direct == 1;
    ms.coarse_max_cells = 27;  // stop at 3 x 3 x 3, where whole coarse cells are solid
    MultigridPoisson mg(b, mask, bc, comm, ms);
    EXPECT_EQ(mg.coarse_direct(), direct == 1);
    EXPECT_EQ(mg.level_cells(mg.levels() - 1), (std::array<int, 3>{3, 3, 3}));
    const auto r = mg.solve(p[direct], rhs, 1e-11, 60);
    EXPECT_LE(r.rel_residual, 1e-11);
    cycles[direct] = r.cycles;
  }
  double diff = 0.0, scale = 0.0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        diff = std::max(diff, std::fabs(p[0](i, j, k) - p[1](i, j, k)));
        scale = std::max(scale, std::fabs(p[1](i, j, k)));
      }
  std::printf("direct vs CG coarse solve: max |dp| / max |p| = %.2e, cycles %d (CG) %d (direct)\n", diff / scale, cycles[0],
              cycles[1]);
  EXPECT_GT(scale, 0.0);
  EXPECT_LE(diff, 1e-8 * scale);
  EXPECT_LE(cycles[1], cycles[0]);
}

namespace {

// Faces of a uniform core of `core` unit cells with `side` cells on each
// side growing geometrically by `ratio` (the far-field stretching of the
// hover grids: at ratio 1.1 the outermost cells are 4.6 times the core's).
std::vector<double> core_and_stretch(int core, int side, double ratio) {
  std::vector<double> w;
  for (int q = side; q >= 1; --q) w.push_back(std::pow(ratio, q));
  for (int q = 0; q < core; ++q) w.push_back(1.0);
  for (int q = 1; q <= side; ++q) w.push_back(std::pow(ratio, q));
  std::vector<double> f{0.0};
  for (double x : w) f.push_back(f.back() + x);
  return f;
}

// V(1,2) cycles (stationary iteration) to reduce the residual of a random
// right-hand side by 1e-6 on the core-and-stretch grid, Dirichlet on every
// face (the hover scenarios' outflow boundaries).
PoissonResult solve_stretched(double ratio, double coarsening_ratio, int post_sweeps, double omega, double rel_tol,
                              int max_cycles, int coarse_post_sweeps = 0) {
  const auto f = core_and_stretch(16, 16, ratio);
  const int n = static_cast<int>(f.size()) - 1;
  const Block b = t::serial_block({f, f, f}, 1);
  MaskField mask(n, n, n, 1);
  SerialComm comm;
  std::array<std::array<PressureBc, 2>, 3> bc{};
  for (auto& s : bc) s = {PressureBc::dirichlet, PressureBc::dirichlet};
  MgSettings ms;
  ms.krylov = false;
  ms.semi_coarsening_ratio = coarsening_ratio;
  ms.post_sweeps = post_sweeps;
  ms.coarse_post_sweeps = coarse_post_sweeps;
  ms.omega = omega;
  MultigridPoisson mg(b, mask, bc, comm, ms);
  Field3 p(n, n, n, 1), rhs(n, n, n, 1);
  std::uint32_t s = 12345u;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        s = s * 1664525u + 1013904223u;
        rhs(i, j, k) = static_cast<double>(s >> 8) / static_cast<double>(1u << 24) - 0.5;
      }
  return mg.solve(p, rhs, rel_tol, max_cycles);
}

int cycles_to_1e6(double ratio, double coarsening_ratio) {
  const auto r = solve_stretched(ratio, coarsening_ratio, 2, 1.0, 1e-6, 200);
  EXPECT_LE(r.rel_residual, 1e-6);
  EXPECT_TRUE(r.converged);
  return r.cycles;
}

}  // namespace

// The semi-coarsening keeps the multigrid rate on stretched grids: the
// cycles to 1e-6 stay bounded and within a factor 1.5 of each other from a
// uniform grid to a stretching ratio of 1.15 (outer cells 9.4 times the
// core's). Full coarsening (ratio 0) loses its rate as the stretching grows;
// its counts are printed for comparison.
TEST(PoissonMultigrid, SemiCoarseningRateIndependentOfStretching) {
  int lo = 1000, hi = 0;
  for (const double ratio : {1.0, 1.05, 1.1, 1.15}) {
    const int semi = cycles_to_1e6(ratio, MgSettings{}.semi_coarsening_ratio);
    const int full = cycles_to_1e6(ratio, 0.0);
    std::printf("stretching ratio %.2f (outer/core %.1f): cycles to 1e-6 semi-coarsening %d, full coarsening %d\n", ratio,
                std::pow(ratio, 16), semi, full);
    lo = std::min(lo, semi);
    hi = std::max(hi, semi);
    EXPECT_LE(semi, 10);
    if (ratio >= 1.1) {
      EXPECT_LT(semi, full);
    }
  }
  EXPECT_LE(hi, 1.5 * lo);
}

namespace {

// p after `cycles` stationary V(pre, 3) cycles with the fused or the
// two-pass smoother (rel_tol 0, so exactly `cycles` run); rel_residual out.
Field3 cycles_with_smoother(const Block& b, const MaskField& mask, BlockComm& comm,
                            const std::array<std::array<PressureBc, 2>, 3>& bc, const Field3& rhs, bool fused, int pre,
                            double omega, double* rel_residual) {
  MgSettings ms;
  ms.omega = omega;
  ms.krylov = false;
  ms.pre_sweeps = pre;
  ms.post_sweeps = 3;
  ms.fused_smoother = fused;
  MultigridPoisson mg(b, mask, bc, comm, ms);
  Field3 p(b.nx(), b.ny(), b.nz(), 1);
  const auto r = mg.solve(p, rhs, 0.0, 3);
  EXPECT_EQ(r.cycles, 3);
  *rel_residual = r.rel_residual;
  return p;
}

}  // namespace

// The fused red-black pass relaxes every cell from the same values as the
// two-pass sweep, so the solution is the same to the last bit (and the
// residual norm, summed in another order, to round-off): on a stretched grid
// with open faces (the separable operator), with blocked cells (the general
// one), without pre-smoothing (the residual handed over from the last
// pass), and with a periodic axis (where the fused pass is not used).
TEST(PoissonMultigrid, FusedSmootherMatchesTwoPassBitwise) {
  const int n = 20;
  const Block b = t::serial_block({t::smooth_stretched_faces(0, 1, n, 0.4), t::uniform_faces(0, 2, n + 2),
                                   t::smooth_stretched_faces(0, 1, n - 3, -0.3)}, 1);
  Field3 rhs(b.nx(), b.ny(), b.nz(), 1);
  MaskField open(b.nx(), b.ny(), b.nz(), 1), blocked(b.nx(), b.ny(), b.nz(), 1);
  for (int k = 0; k < 6; ++k)
    for (int j = 3; j < 9; ++j)
      for (int i = 5; i < 11; ++i) blocked(i, j, k) = kSolidNoSlip;
  std::array<std::array<PressureBc, 2>, 3> bc{};
  bc[0] = {PressureBc::dirichlet, PressureBc::neumann};
  bc[1] = {PressureBc::neumann, PressureBc::dirichlet};
  bc[2] = {PressureBc::dirichlet, PressureBc::dirichlet};
  struct Variant { const char* name; const MaskField* mask; bool periodic_x; int pre; double omega; };
  for (const Variant& v : {Variant{"open", &open, false, 1, 1.0}, Variant{"blocked", &blocked, false, 1, 1.0},
                           Variant{"no pre-smoothing", &open, false, 0, 1.0}, Variant{"periodic x", &blocked, true, 1, 1.0},
                           Variant{"over-relaxed", &blocked, false, 1, 1.15}}) {
    for (int k = 0; k < b.nz(); ++k)
      for (int j = 0; j < b.ny(); ++j)
        for (int i = 0; i < b.nx(); ++i)
          rhs(i, j, k) = (*v.mask)(i, j, k) == kFluid ? std::sin(0.9 * i + 0.4 * j) * std::cos(0.3 * k) + 0.02 * j : 0.0;
    SerialComm comm({v.periodic_x, false, false});
    auto bcv = bc;
    if (v.periodic_x) bcv[0] = {PressureBc::periodic, PressureBc::periodic};
    double res[2] = {0.0, 0.0};
    const Field3 fused = cycles_with_smoother(b, *v.mask, comm, bcv, rhs, true, v.pre, v.omega, &res[0]);
    const Field3 two = cycles_with_smoother(b, *v.mask, comm, bcv, rhs, false, v.pre, v.omega, &res[1]);
    long long differ = 0;
    double scale = 0.0;
    for (int k = 0; k < b.nz(); ++k)
      for (int j = 0; j < b.ny(); ++j)
        for (int i = 0; i < b.nx(); ++i) {
          differ += fused(i, j, k) != two(i, j, k);
          scale = std::max(scale, std::fabs(two(i, j, k)));
        }
    std::printf("%s: relative residual after 3 cycles %.3e (fused) %.3e (two-pass)\n", v.name, res[0], res[1]);
    EXPECT_EQ(differ, 0) << v.name;
    EXPECT_GT(scale, 0.0) << v.name;
    // The three cycles did multigrid work (a V-cycle reduces the residual by
    // 0.2 or better here: below 0.2^3) and stopped well above round-off
    // (about 1e-15 of ||rhs||), so the bitwise agreement is of two
    // iterations in progress, not of two solutions both converged to
    // round-off.
    EXPECT_LT(res[1], 8e-3) << v.name;
    EXPECT_GT(res[1], 1e-10) << v.name;
    EXPECT_NEAR(res[0], res[1], 1e-12 * res[1]) << v.name;
  }
}

// Over-relaxing the finest level's red-black sweeps by 1.15 reduces the
// residual more per V(1,3) cycle than plain Gauss-Seidel on the stretched
// grid; far past the optimum (1.8) it reduces it less, so the factor is
// doing work, not ignored. The 2.75 ft benchmark's cycle (that, with V(1,1)
// on the coarser levels) keeps a rate better than 0.1 per cycle (here
// behind the default V(1,2); on the benchmark's developed wake it reaches
// the tolerance in one cycle where V(1,2) needs two, docs/cfd.md).
TEST(PoissonMultigrid, OverRelaxedSweepsConvergeFaster) {
  const double ratio = MgSettings{}.semi_coarsening_ratio;
  const double plain = solve_stretched(1.1, ratio, 3, 1.0, 0.0, 3).rel_residual;
  const double over = solve_stretched(1.1, ratio, 3, 1.15, 0.0, 3).rel_residual;
  const double far = solve_stretched(1.1, ratio, 3, 1.8, 0.0, 3).rel_residual;
  const double bench = solve_stretched(1.1, ratio, 3, 1.15, 0.0, 3, 1).rel_residual;
  const double v12 = solve_stretched(1.1, ratio, 2, 1.0, 0.0, 3).rel_residual;
  std::printf("V(1,3), stretching 1.1, residual after 3 cycles: omega 1.0 %.3e, 1.15 %.3e, 1.8 %.3e; "
              "benchmark cycle %.3e, V(1,2) %.3e\n", plain, over, far, bench, v12);
  EXPECT_LT(over, 0.8 * plain);
  EXPECT_GT(far, over);
  EXPECT_LT(bench, 1e-3);
  // Every cycle here is a working multigrid cycle: the residual reduction per
  // cycle, (residual after 3)^(1/3), is at most 0.1 (the grid-independent
  // rate of a red-black Gauss-Seidel V-cycle with semi-coarsening on this
  // grid, SemiCoarseningRateIndependentOfStretching), and three cycles stay
  // far above round-off (1e-15), so the comparisons above are between rates,
  // not between converged solutions.
  for (const double r : {plain, over, bench, v12}) {
    EXPECT_LT(std::cbrt(r), 0.1);
    EXPECT_GT(r, 1e-10);
  }
}
