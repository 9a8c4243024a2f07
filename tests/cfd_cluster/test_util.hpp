#pragma once
// Small helpers shared by the CFD tests: uniform / stretched blocks on one
// rank, all-fluid masks.

#include <array>
#include <vector>

#include "grid/axis.hpp"
#include "grid/block.hpp"
#include "numerics/field.hpp"

namespace pilcfd::cfd::test {

inline std::vector<double> uniform_faces(double lo, double hi, int n) {
  std::vector<double> f(static_cast<std::size_t>(n + 1));
  for (int i = 0; i <= n; ++i) f[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / n;
  return f;
}

// Smoothly stretched faces on [lo, hi]: x = lo + (hi-lo) (s + a sin(2 pi s) / (2 pi)), |a| < 1.
inline std::vector<double> smooth_stretched_faces(double lo, double hi, int n, double a) {
  std::vector<double> f(static_cast<std::size_t>(n + 1));
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    f[static_cast<std::size_t>(i)] = lo + (hi - lo) * (s - a * std::sin(2.0 * 3.14159265358979323846 * s) / (2.0 * 3.14159265358979323846));
  }
  return f;
}

inline Block serial_block(const std::array<std::vector<double>, 3>& faces, int g) {
  return make_block(faces, {0, 0, 0},
                    {static_cast<int>(faces[0].size()) - 1, static_cast<int>(faces[1].size()) - 1,
                     static_cast<int>(faces[2].size()) - 1},
                    g);
}

}  // namespace pilcfd::cfd::test
