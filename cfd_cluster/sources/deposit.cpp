#include "sources/deposit.hpp"

namespace pilcfd::cfd {

DepositReport deposit_sources(std::span<const SourcePoint> points, const CellLocator& locator, FlowSolver& solver) {
  DepositReport rep;
  const Block& b = solver.block();
  const int n[3] = {b.nx(), b.ny(), b.nz()};
  for (const SourcePoint& s : points) {
    const auto cell = locator.locate(s.x_m);
    if (!cell) continue;
    const auto& c = *cell;
    bool counted = false;
    for (int comp = 0; comp < 3; ++comp) {
      // Tangential indices must be owned cells; the normal face index may be
      // 0 .. n (face n is the redundant copy of the neighbour's face 0).
      bool ok = true;
      for (int d = 0; d < 3; ++d)
        if (d != comp && (c[static_cast<std::size_t>(d)] < 0 || c[static_cast<std::size_t>(d)] >= n[d])) ok = false;
      if (!ok) continue;
      const double half = 0.5 * s.f_N[static_cast<std::size_t>(comp)];
      for (int side = 0; side < 2; ++side) {
        std::array<int, 3> q = c;
        q[static_cast<std::size_t>(comp)] += side;
        if (q[static_cast<std::size_t>(comp)] < 0 || q[static_cast<std::size_t>(comp)] > n[comp]) continue;
        solver.add_force(comp, q[0], q[1], q[2], half);
      }
      if (c[static_cast<std::size_t>(comp)] >= 0 && c[static_cast<std::size_t>(comp)] < n[comp]) counted = true;
    }
    if (counted) ++rep.points_here;
  }
  return rep;
}

std::array<double, 3> applied_force_N(const FlowSolver& solver) {
  const Block& b = solver.block();
  std::array<double, 3> total{0.0, 0.0, 0.0};
  const int n[3] = {b.nx(), b.ny(), b.nz()};
  for (int c = 0; c < 3; ++c) {
    // Owned faces: 0 .. n-1, plus n on the domain's high end.
    int hi[3] = {n[0] - 1, n[1] - 1, n[2] - 1};
    if (solver.comm().physical_boundary(c, 1)) hi[c] = n[c];
    const Field3& f = solver.force(c);
    for (int k = 0; k <= hi[2]; ++k)
      for (int j = 0; j <= hi[1]; ++j)
        for (int i = 0; i <= hi[0]; ++i)
          if (solver.active(c, i, j, k)) total[static_cast<std::size_t>(c)] += f(i, j, k);
  }
  solver.comm().sum_in_place(total);
  return total;
}

}  // namespace pilcfd::cfd
