#pragma once
// Deposits source points onto the staggered faces, force-conserving.
//
// A point's force goes to the cell whose centre is nearest (CellLocator);
// each Cartesian component is split in equal halves onto that cell's two
// faces normal to it (fx onto the u-faces i and i+1, ...). The face carries
// the force in newtons; the momentum equation divides by rho and the face's
// control volume (numerics/flow_solver.cpp), so the total force on the air
// equals the sum of the point forces to round-off whatever the grid. Each
// rank deposits on every face of its arrays that a halo cell touches, so the
// block-interface faces computed on both sides carry the same force.

#include <array>
#include <span>

#include "numerics/flow_solver.hpp"
#include "sources/locator.hpp"
#include "sources/source_point.hpp"

namespace pilcfd::cfd {

struct DepositReport {
  long long points_here = 0;  // points whose cell this rank's region holds
};

DepositReport deposit_sources(std::span<const SourcePoint> points, const CellLocator& locator, FlowSolver& solver);

// Sum over all ranks of the force on the faces the momentum equation
// updates (owned, open), N. Equals the prescribed total when every point
// lies in open fluid.
std::array<double, 3> applied_force_N(const FlowSolver& solver);

}  // namespace pilcfd::cfd
