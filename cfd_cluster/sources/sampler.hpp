#pragma once
// Velocity at query points: trilinear interpolation of each staggered
// component on its own lattice (u on (x_f, y_c, z_c), ...). Collective: the
// rank whose owned region holds a point evaluates it, a sum gathers them.
// A point outside the domain gets NaN.

#include <array>
#include <span>
#include <vector>

#include "numerics/flow_solver.hpp"

namespace pilcfd::cfd {

std::vector<std::array<double, 3>> sample_velocity(const FlowSolver& solver,
                                                   std::span<const std::array<double, 3>> points_m);

}  // namespace pilcfd::cfd
