#include "sources/sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pilcfd::cfd {
namespace {

// Index i and weight t with coords[i] <= x <= coords[i+1] (local index
// space: coords are given with their ghost offset g).
void bracket(const std::vector<double>& coords, int g, double x, int& i, double& t) {
  auto it = std::upper_bound(coords.begin(), coords.end(), x);
  int q = static_cast<int>(it - coords.begin()) - 1;
  q = std::clamp(q, 0, static_cast<int>(coords.size()) - 2);
  t = (x - coords[static_cast<std::size_t>(q)]) / (coords[static_cast<std::size_t>(q + 1)] - coords[static_cast<std::size_t>(q)]);
  t = std::clamp(t, 0.0, 1.0);
  i = q - g;
}

}  // namespace

std::vector<std::array<double, 3>> sample_velocity(const FlowSolver& solver,
                                                   std::span<const std::array<double, 3>> pts) {
  const Block& b = solver.block();
  const auto& ax = b.axis;
  std::vector<double> buf(pts.size() * 4, 0.0);
  for (std::size_t p = 0; p < pts.size(); ++p) {
    const auto& x = pts[p];
    bool own = true;
    for (int d = 0; d < 3; ++d) {
      const auto& a = ax[static_cast<std::size_t>(d)];
      const double lo = a.face(0), hi = a.face(a.n);
      const bool high_end = a.offset + a.n == a.global_n;
      if (x[static_cast<std::size_t>(d)] < lo || x[static_cast<std::size_t>(d)] > hi ||
          (x[static_cast<std::size_t>(d)] == hi && !high_end))
        own = false;
    }
    if (!own) continue;
    for (int c = 0; c < 3; ++c) {
      int idx[3];
      double t[3];
      for (int d = 0; d < 3; ++d) {
        const auto& a = ax[static_cast<std::size_t>(d)];
        bracket(d == c ? a.xf : a.xc, a.g, x[static_cast<std::size_t>(d)], idx[d], t[d]);
      }
      const Field3& u = solver.velocity(c);
      double v = 0.0;
      for (int q = 0; q < 8; ++q) {
        const int di = q & 1, dj = (q >> 1) & 1, dk = (q >> 2) & 1;
        const double w = (di ? t[0] : 1 - t[0]) * (dj ? t[1] : 1 - t[1]) * (dk ? t[2] : 1 - t[2]);
        v += w * u(idx[0] + di, idx[1] + dj, idx[2] + dk);
      }
      buf[4 * p + static_cast<std::size_t>(c)] = v;
    }
    buf[4 * p + 3] = 1.0;
  }
  solver.comm().sum_in_place(buf);
  std::vector<std::array<double, 3>> out(pts.size());
  for (std::size_t p = 0; p < pts.size(); ++p) {
    const double cnt = buf[4 * p + 3];
    for (std::size_t c = 0; c < 3; ++c)
      out[p][c] = cnt > 0.0 ? buf[4 * p + c] / cnt : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

}  // namespace pilcfd::cfd
