#include "io/slices.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>

#include "io/collective.hpp"
#include "pilcfd/common/files.hpp"

namespace pilcfd::cfd {

void write_slice(const std::filesystem::path& file, const FlowSolver& s, const SliceSpec& sl) {
  const Block& b = s.block();
  const int d = sl.axis, d1 = d == 0 ? 1 : 0, d2 = d == 2 ? 1 : 2;
  const auto& gf = b.global_faces;
  const auto& f = gf[static_cast<std::size_t>(d)];
  const int layer = std::clamp(static_cast<int>(std::upper_bound(f.begin(), f.end(), sl.at_m) - f.begin()) - 1, 0,
                               static_cast<int>(f.size()) - 2);
  const int n1 = static_cast<int>(gf[static_cast<std::size_t>(d1)].size()) - 1;
  const int n2 = static_cast<int>(gf[static_cast<std::size_t>(d2)].size()) - 1;
  std::vector<double> buf(static_cast<std::size_t>(4 * n1 * n2), 0.0);
  const auto& ax = b.axis;
  const int local = layer - ax[static_cast<std::size_t>(d)].offset;
  if (local >= 0 && local < ax[static_cast<std::size_t>(d)].n) {
    for (int b2 = 0; b2 < ax[static_cast<std::size_t>(d2)].n; ++b2)
      for (int b1 = 0; b1 < ax[static_cast<std::size_t>(d1)].n; ++b1) {
        int idx[3];
        idx[d] = local;
        idx[d1] = b1;
        idx[d2] = b2;
        double v[3];
        for (int c = 0; c < 3; ++c) {
          int p[3] = {idx[0], idx[1], idx[2]};
          p[c] += 1;
          v[c] = 0.5 * (s.velocity(c)(idx[0], idx[1], idx[2]) + s.velocity(c)(p[0], p[1], p[2]));
        }
        const bool solid = s.mask()(idx[0], idx[1], idx[2]) != kFluid;
        const std::size_t g1 = static_cast<std::size_t>(b1 + ax[static_cast<std::size_t>(d1)].offset);
        const std::size_t g2 = static_cast<std::size_t>(b2 + ax[static_cast<std::size_t>(d2)].offset);
        const std::size_t q = g2 * static_cast<std::size_t>(n1) + g1;
        const std::size_t plane = static_cast<std::size_t>(n1 * n2);
        buf[q] = solid ? std::nan("") : std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        for (int c = 0; c < 3; ++c) buf[plane * static_cast<std::size_t>(c + 1) + q] = solid ? std::nan("") : v[c];
      }
  }
  s.comm().sum_in_place(buf);
  collectively(s.comm(), [&] {
    if (s.comm().rank() != 0) return;
    std::filesystem::create_directories(file.parent_path());
    files::write_atomically(file, [&](std::ostream& o) {
      const char* names = "xyz";
      o << "# pilcfd-slice v1 normal=" << names[d] << " at_m=" << sl.at_m << " layer=" << layer << " time_s=" << s.time_s()
        << " step=" << s.step_count() << "\n# blocks: speed_mps u_mps v_mps w_mps, each n2 rows of n1 values; NaN = solid\n";
      o << names[d1] << " " << names[d2] << " " << n1 << " " << n2 << "\n" << std::setprecision(9);
      auto centres = [&](int a) {
        const auto& g = gf[static_cast<std::size_t>(a)];
        for (std::size_t i = 0; i + 1 < g.size(); ++i) o << 0.5 * (g[i] + g[i + 1]) << (i + 2 < g.size() ? " " : "\n");
      };
      centres(d1);
      centres(d2);
      o << std::setprecision(6);
      for (int blk = 0; blk < 4; ++blk)
        for (int r = 0; r < n2; ++r)
          for (int c = 0; c < n1; ++c)
            o << buf[static_cast<std::size_t>(blk * n1 * n2 + r * n1 + c)] << (c + 1 < n1 ? " " : "\n");
    });
  });
}

}  // namespace pilcfd::cfd
