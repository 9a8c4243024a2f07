#include "grid/block.hpp"

#include <stdexcept>

namespace pilcfd::cfd {

LocalAxis make_local_axis(const std::vector<double>& gf, int offset, int n, int g) {
  LocalAxis a;
  a.n = n;
  a.g = g;
  a.offset = offset;
  a.global_n = static_cast<int>(gf.size()) - 1;
  if (offset < 0 || n < 1 || offset + n > a.global_n) throw std::invalid_argument("make_local_axis: bad range");
  const int gn = a.global_n;
  // Global face coordinate for any index, mirrored beyond the domain ends.
  auto face = [&](int I) {
    if (I < 0) return 2.0 * gf[0] - gf[static_cast<std::size_t>(-I)];
    if (I > gn) return 2.0 * gf[static_cast<std::size_t>(gn)] - gf[static_cast<std::size_t>(2 * gn - I)];
    return gf[static_cast<std::size_t>(I)];
  };
  const int nf = n + 2 * g + 1;
  a.xf.resize(static_cast<std::size_t>(nf));
  for (int i = -g; i <= n + g; ++i) a.xf[static_cast<std::size_t>(i + g)] = face(offset + i);
  a.xc.resize(static_cast<std::size_t>(nf - 1));
  a.dx.resize(static_cast<std::size_t>(nf - 1));
  for (int i = -g; i < n + g; ++i) {
    const double lo = face(offset + i), hi = face(offset + i + 1);
    a.xc[static_cast<std::size_t>(i + g)] = 0.5 * (lo + hi);
    a.dx[static_cast<std::size_t>(i + g)] = hi - lo;
  }
  a.dxc.assign(static_cast<std::size_t>(nf - 1), 0.0);
  for (int i = -g + 1; i < n + g; ++i)
    a.dxc[static_cast<std::size_t>(i + g)] = a.centre(i) - a.centre(i - 1);
  a.dxc[0] = a.dx[0];
  return a;
}

Block make_block(const std::array<std::vector<double>, 3>& gf, const std::array<int, 3>& offset,
                 const std::array<int, 3>& n, int g) {
  Block b;
  b.g = g;
  b.global_faces = gf;
  for (int d = 0; d < 3; ++d) b.axis[static_cast<std::size_t>(d)] = make_local_axis(gf[static_cast<std::size_t>(d)], offset[static_cast<std::size_t>(d)], n[static_cast<std::size_t>(d)], g);
  return b;
}

std::array<int, 2> split_range(int global_n, int parts, int p) {
  const int base = global_n / parts, extra = global_n % parts;
  const int count = base + (p < extra ? 1 : 0);
  const int offset = p * base + (p < extra ? p : extra);
  return {offset, count};
}

}  // namespace pilcfd::cfd
