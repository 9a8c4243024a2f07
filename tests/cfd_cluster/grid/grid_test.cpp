#include <gtest/gtest.h>

#include <cmath>

#include "grid/axis.hpp"
#include "grid/block.hpp"

using namespace pilcfd::cfd;

TEST(StretchedAxis, UniformCoreAndBoundedRatioEndingOnTheDomain) {
  AxisSpec s{-76.2, 76.2, -12.192, 12.192, 1.2192, 1.1};
  const auto f = stretched_axis(s);
  EXPECT_DOUBLE_EQ(f.front(), -76.2);
  EXPECT_NEAR(f.back(), 76.2, 1e-12);
  int core = 0;
  for (std::size_t i = 1; i < f.size(); ++i) {
    if (f[i - 1] >= -12.192 - 1e-9 && f[i] <= 12.192 + 1e-9) {
      EXPECT_NEAR(f[i] - f[i - 1], 1.2192, 1e-9);
      ++core;
    }
  }
  EXPECT_EQ(core, 20);
  EXPECT_LE(max_width_ratio(f), 1.1 + 1e-9);
  for (std::size_t i = 1; i < f.size(); ++i) EXPECT_GT(f[i], f[i - 1]);
}

TEST(StretchedAxis, RefusesCoreOutsideDomain) {
  EXPECT_THROW(stretched_axis(AxisSpec{0, 1, -0.5, 0.5, 0.1, 1.1}), std::invalid_argument);
}

TEST(NodeFile, ReadsThePeerGrid) {
  const auto ax = read_node_file(PILCFD_SOURCE_DIR "/data/bench/hover_4ft_grid_nodes.txt");
  ASSERT_EQ(ax.size(), 3u);
  for (const auto& a : ax) EXPECT_EQ(a.size(), 73u);
  EXPECT_NEAR(ax[2][40], -0.6096, 1e-9);
  EXPECT_LE(max_width_ratio(ax[0]), 1.1);
}

TEST(Block, SplitCoversAllCellsOnce) {
  int total = 0;
  for (int p = 0; p < 3; ++p) {
    const auto r = split_range(73, 3, p);
    EXPECT_EQ(r[0], total);
    total += r[1];
  }
  EXPECT_EQ(total, 73);
}

TEST(Block, GhostCoordinatesMirrorTheBoundary) {
  std::vector<double> f{0.0, 1.0, 3.0, 6.0};
  const LocalAxis a = make_local_axis(f, 0, 3, 2);
  EXPECT_DOUBLE_EQ(a.face(-1), -1.0);
  EXPECT_DOUBLE_EQ(a.face(4), 9.0);
  EXPECT_DOUBLE_EQ(a.centre(1), 2.0);
  EXPECT_DOUBLE_EQ(a.centre_distance(1), 1.5);
}
