// Table lookups: interpolation, clamping at both ends, uniform and
// non-uniform axes, the C81 / 360-degree switch, and the CSV checks.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fdm/core/table.hpp"
#include "fdm/rotor/airfoil.hpp"
#include "pilcfd/common/units.hpp"
#include "test_support.hpp"

using namespace pilcfd::fdm;

namespace {
std::filesystem::path write_tmp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("pilcfd_fdm_" + name);
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST(Table1D, InterpolatesAndClamps) {
  const Table1D t({0.0, 1.0, 3.0}, {10.0, 20.0, 0.0}, "t");
  EXPECT_DOUBLE_EQ(t(0.5), 15.0);
  EXPECT_DOUBLE_EQ(t(2.0), 10.0);   // non-uniform interval
  EXPECT_DOUBLE_EQ(t(-5.0), 10.0);  // clamped below
  EXPECT_DOUBLE_EQ(t(99.0), 0.0);   // clamped above
  EXPECT_DOUBLE_EQ(t(1.0), 20.0);
  const Table1D u({-2.0, 0.0, 2.0, 4.0}, {4.0, 0.0, 4.0, 16.0}, "uniform");
  EXPECT_DOUBLE_EQ(u(3.0), 10.0);
  EXPECT_DOUBLE_EQ(u(4.0), 16.0);
  EXPECT_DOUBLE_EQ(u(-1.0), 2.0);
}

TEST(Table1D, RefusesNonMonotonicAxis) {
  EXPECT_THROW(Table1D({0.0, 1.0, 1.0}, {1.0, 2.0, 3.0}, "dup"), TableError);
  EXPECT_THROW(Table1D({0.0, 2.0, 1.0}, {1.0, 2.0, 3.0}, "back"), TableError);
  EXPECT_THROW(Table1D({0.0, 1.0}, {1.0}, "size"), TableError);
}

TEST(Table2D, BilinearAndClamped) {
  // v = x + 10 y on a 2 x 3 grid.
  const Table2D t({0.0, 1.0}, {0.0, 1.0, 2.0}, {0.0, 10.0, 20.0, 1.0, 11.0, 21.0}, "g");
  EXPECT_DOUBLE_EQ(t(0.5, 0.5), 5.5);
  EXPECT_DOUBLE_EQ(t(0.25, 1.5), 15.25);
  EXPECT_DOUBLE_EQ(t(-1.0, 5.0), 20.0);  // both clamped
  EXPECT_DOUBLE_EQ(t(2.0, -1.0), 1.0);
}

TEST(Csv, NamesFileRowAndColumnOfBadCells) {
  const auto bad = write_tmp("bad.csv", "x,y\n0,1\n1,abc\n");
  try {
    read_csv(bad);
    FAIL() << "accepted a non-numeric cell";
  } catch (const TableError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("pilcfd_fdm_bad.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("row 3"), std::string::npos) << m;
    EXPECT_NE(m.find("\"y\""), std::string::npos) << m;
  }
  const auto short_row = write_tmp("short.csv", "x,y\n0,1\n1\n");
  EXPECT_THROW(read_csv(short_row), TableError);
  EXPECT_THROW(read_csv("/nonexistent/table.csv"), TableError);
  const auto nonmono = write_tmp("nonmono.csv", "x,y\n0,1\n2,1\n1,3\n");
  try {
    table_from_columns(read_csv(nonmono), "x", "y");
    FAIL() << "accepted a non-monotonic axis";
  } catch (const TableError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("strictly increasing"), std::string::npos) << m;
    EXPECT_NE(m.find("entry 3"), std::string::npos) << m;
  }
}

TEST(Airfoil, C81WithinRangeAnd360Outside) {
  const auto& af = pilcfd::fdm::test::uh60a().main_rotor.airfoil;
  const auto dir = pilcfd::fdm::test::uh60a_dir();
  const Table2D cl = table_from_grid(read_csv(dir / "sc1095_c81_cl.csv"));
  const Table1D cl360 = table_from_columns(read_csv(dir / "sc1095_360.csv"), "alpha_deg", "cl");
  using pilcfd::units::deg_to_rad;
  // Inside +-32 deg: the C81 table, interpolated in Mach and alpha.
  EXPECT_DOUBLE_EQ(af.evaluate(deg_to_rad(5.0), 0.45).cl, cl(0.45, 5.0));
  // Outside: the 360-degree table, Mach independent.
  EXPECT_DOUBLE_EQ(af.evaluate(deg_to_rad(100.0), 0.3).cl, cl360(100.0));
  EXPECT_DOUBLE_EQ(af.evaluate(deg_to_rad(100.0), 0.8).cl, cl360(100.0));
  // Reverse flow wraps: 190 deg is -170 deg.
  EXPECT_NEAR(af.evaluate(deg_to_rad(190.0), 0.2).cl, cl360(-170.0), 1e-12);
  // Lift-curve slope near zero about 0.107 / deg (SC1095 at M = 0.3).
  const double slope = (af.evaluate(deg_to_rad(4.0), 0.3).cl - af.evaluate(deg_to_rad(0.0), 0.3).cl) / 4.0;
  EXPECT_NEAR(slope, 0.107, 0.01);
}

// A clamped lookup is counted (core/table.hpp), never silent; the value is
// the same as without counting.
TEST(Table1D, CountsLookupsOutsideItsAxis) {
  const Table1D t({0.0, 1.0, 3.0}, {10.0, 20.0, 0.0}, "t", "t.csv");
  EXPECT_EQ(t.name(), "t.csv");
  EXPECT_DOUBLE_EQ(t(0.0), 10.0);  // the end points are inside
  EXPECT_DOUBLE_EQ(t(3.0), 0.0);
  EXPECT_DOUBLE_EQ(t(2.0), 10.0);
  EXPECT_EQ(t.range_queries(), 0u);
  EXPECT_DOUBLE_EQ(t(-5.0), 10.0);
  EXPECT_DOUBLE_EQ(t(99.0), 0.0);
  EXPECT_DOUBLE_EQ(t(std::nan("")), 10.0);  // NaN clamps to the first point, and counts
  EXPECT_EQ(t.range_queries(), 3u);
  // A copy counts on its own.
  const Table1D c = t;
  c(100.0);
  EXPECT_EQ(c.range_queries(), 4u);
  EXPECT_EQ(t.range_queries(), 3u);
  TableRangeQueries q;
  t.count_range_queries(q);
  c.count_range_queries(q);
  EXPECT_EQ(q.at("t.csv"), 7u);
}

TEST(Table2D, CountsALookupOutsideEitherAxisOnce) {
  const Table2D t({0.0, 1.0}, {0.0, 1.0, 2.0}, {0.0, 10.0, 20.0, 1.0, 11.0, 21.0}, "g");
  EXPECT_EQ(t.name(), "g");
  t(0.5, 0.5);
  t(1.0, 2.0);
  EXPECT_EQ(t.range_queries(), 0u);
  t(-1.0, 5.0);  // both axes: one lookup
  t(0.5, 2.5);
  t(1.5, 1.0);
  EXPECT_EQ(t.range_queries(), 3u);
}
