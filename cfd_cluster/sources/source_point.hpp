#pragma once
// A momentum source: position (m) and the force (N) of the rotor ON the air,
// CFD frame. Downward in hover (the reaction of the thrust).

#include <array>

namespace pilcfd::cfd {

struct SourcePoint {
  std::array<double, 3> x_m{};
  std::array<double, 3> f_N{};
};

}  // namespace pilcfd::cfd
