// The search: the brute-force scan, the k-d tree and the O(1) index path
// of the uniform core select the same cells for random points in the core
// and in the stretched regions, on a whole-domain block and on a block of a
// decomposition (ghost cells included); the containing cell is the one
// whose faces bracket the point; bounded and unbounded search agree.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "grid/axis.hpp"
#include "sources/locator.hpp"
#include "test_util.hpp"

using namespace pilcfd::cfd;
namespace t = pilcfd::cfd::test;

namespace {

std::array<std::vector<double>, 3> stretched_faces() {
  const auto f = stretched_axis(AxisSpec{-30, 30, -10, 10, 1.0, 1.1});
  const auto fz = stretched_axis(AxisSpec{-30, 20, -12, 6, 1.0, 1.1});
  return {f, f, fz};
}

// Nearest centre along each axis by a plain scan (the grid is a tensor
// product, so the nearest centre in 3-D is the nearest on each axis).
std::array<int, 3> scan_nearest(const Block& b, const std::array<double, 3>& p) {
  std::array<int, 3> out{};
  for (std::size_t d = 0; d < 3; ++d) {
    double best = 1e300;
    for (int i = -2; i <= b.axis[d].n + 1; ++i) {
      const double dist = std::fabs(b.axis[d].centre(i) - p[d]);
      if (dist < best) { best = dist; out[d] = i; }
    }
  }
  return out;
}

void check_methods_agree(const Block& b, std::mt19937& rng, int points, int& in_core, int& outside_core) {
  const CellLocator loc(b);
  std::array<std::uniform_real_distribution<double>, 3> X;
  for (std::size_t d = 0; d < 3; ++d) X[d] = std::uniform_real_distribution<double>(b.axis[d].face(-1), b.axis[d].face(b.axis[d].n + 1));
  for (int q = 0; q < points; ++q) {
    const std::array<double, 3> p{X[0](rng), X[1](rng), X[2](rng)};
    const auto want = scan_nearest(b, p);
    const auto brute = loc.nearest_centre(p, SearchMethod::brute_force);
    const auto tree = loc.nearest_centre(p, SearchMethod::kd_tree);
    const auto fast = loc.nearest_centre(p, SearchMethod::indexed);
    ASSERT_EQ(brute, want) << q;
    ASSERT_EQ(tree, want) << q;
    ASSERT_EQ(fast, want) << q;
    std::optional<std::array<int, 3>> cells[3];
    int m = 0;
    for (SearchMethod method : {SearchMethod::brute_force, SearchMethod::kd_tree, SearchMethod::indexed})
      cells[m++] = loc.cell_of(p, SearchOptions{method, q % 2 == 0});
    ASSERT_TRUE(cells[0].has_value());
    EXPECT_EQ(cells[1], cells[0]);
    EXPECT_EQ(cells[2], cells[0]);
    for (std::size_t d = 0; d < 3; ++d) {
      const int c = (*cells[0])[d];
      EXPECT_LE(b.axis[d].face(c), p[d]);
      EXPECT_LT(p[d], b.axis[d].face(c + 1));
      EXPECT_EQ(c, containing_cell(b.axis[d], p[d]));
    }
    (loc.in_core(p) ? in_core : outside_core) += 1;
  }
}

}  // namespace

TEST(Locator, BruteForceTreeAndIndexPathSelectTheSameCells) {
  std::mt19937 rng(7);
  int core = 0, stretched = 0;
  const Block whole = t::serial_block(stretched_faces(), 3);
  check_methods_agree(whole, rng, 3000, core, stretched);
  // A block of a 2 x 1 x 3 decomposition whose ghost layers reach into the
  // neighbours' cells and, on the low side, beyond the domain.
  const auto faces = stretched_faces();
  std::array<int, 3> off{}, n{};
  const int parts[3] = {2, 1, 3}, which[3] = {1, 0, 1};
  for (std::size_t d = 0; d < 3; ++d) {
    const auto r = split_range(static_cast<int>(faces[d].size()) - 1, parts[d], which[d]);
    off[d] = r[0];
    n[d] = r[1];
  }
  const Block part = make_block(faces, off, n, 3);
  check_methods_agree(part, rng, 3000, core, stretched);
  EXPECT_GT(core, 200);
  EXPECT_GT(stretched, 2000);
}

TEST(Locator, PointsOutsideTheRegionAreNotThisRanks) {
  const Block b = t::serial_block(stretched_faces(), 3);
  const CellLocator loc(b);
  for (SearchMethod m : {SearchMethod::brute_force, SearchMethod::kd_tree, SearchMethod::indexed})
    for (bool bounded : {true, false}) {
      const SearchOptions o{m, bounded};
      EXPECT_FALSE(loc.cell_of({0.0, 0.0, 1000.0}, o));
      EXPECT_FALSE(loc.cell_of({b.axis[0].face(-1) - 1e-9, 0.0, 0.0}, o));
      EXPECT_FALSE(loc.cell_of({0.0, b.axis[1].face(b.axis[1].n + 1), 0.0}, o));
      const auto c = loc.cell_of({b.axis[0].face(-1), 0.0, 0.0}, o);
      ASSERT_TRUE(c);
      EXPECT_EQ((*c)[0], -1);
    }
}
