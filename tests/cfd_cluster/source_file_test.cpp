// The source-point file reader: every number form std::from_chars reads
// (scientific notation included, which the old reader dropped without a
// word), comments and the optional header; a malformed line is refused with
// the file and line number, and a case naming such a file is refused at load.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/case_config.hpp"
#include "pilcfd/common/config.hpp"
#include "sources/disk.hpp"

using namespace pilcfd::cfd;

namespace {

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("pilcfd_srcfile_" + name);
  std::ofstream(p) << text;
  return p;
}

std::string refusal(const std::string& name, const std::string& text) {
  const auto p = write(name, text);
  try {
    read_source_file(p.string());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << name << ": not refused";
  return {};
}

}  // namespace

TEST(SourceFile, ReadsScientificNotationCommentsAndHeader) {
  const auto p = write("ok.csv",
                       "# rotor sources, CFD frame\n"
                       "x_m,y_m,z_m,fx_N,fy_N,fz_N\n"
                       "\n"
                       "1.5, -2.0, 3.25, 1e-05, -2.5E+2, +4\n"
                       "   # an indented comment\n"
                       "0 0 0 0.0 -1.0e3 6.02214076e23\n"
                       "-1e-300,2,3,4,5,-6.5e-1\r\n");
  const auto pts = read_source_file(p.string());
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[0].x_m, (std::array<double, 3>{1.5, -2.0, 3.25}));
  EXPECT_EQ(pts[0].f_N, (std::array<double, 3>{1e-05, -250.0, 4.0}));
  EXPECT_EQ(pts[1].f_N[1], -1000.0);
  EXPECT_EQ(pts[1].f_N[2], 6.02214076e23);
  EXPECT_EQ(pts[2].x_m[0], -1e-300);
  EXPECT_EQ(pts[2].f_N[2], -0.65);
}

TEST(SourceFile, RefusesMalformedLinesWithFileAndLine) {
  const std::string head = "# two good lines, then a bad one\n1,2,3,4,5,6\n1,2,3,4,5,6\n";
  struct Bad { const char* name; const char* line; const char* says; };
  for (const Bad& b : {Bad{"letters", "1,2,3,4,5,abc\n", "field 6 'abc'"},
                       Bad{"short", "1,2,3,4,5\n", "found 5 fields"},
                       Bad{"long", "1,2,3,4,5,6,7\n", "found 7 fields"},
                       Bad{"empty_field", "1,2,,4,5,6\n", "field 3 ''"},
                       Bad{"trailing", "1,2,3,4,5,6x\n", "field 6 '6x'"},
                       Bad{"nan", "1,2,3,nan,5,6\n", "field 4 'nan'"},
                       Bad{"inf", "1,2,3,4,inf,6\n", "field 5 'inf'"},
                       Bad{"overflow", "1,2,3,4,5,1e999\n", "field 6 '1e999'"},
                       Bad{"late_header", "x_m,y_m,z_m,fx_N,fy_N,fz_N\n", "field 1 'x_m'"}}) {
    const std::string file = std::string("bad_") + b.name + ".csv";
    const auto m = refusal(file, head + b.line);
    EXPECT_NE(m.find(file + ":4: "), std::string::npos) << b.name << ": " << m;
    EXPECT_NE(m.find(b.says), std::string::npos) << b.name << ": " << m;
  }
}

TEST(SourceFile, CaseWithMalformedFileRefusedAtLoad) {
  const auto pts = write("case_bad.csv", "1,2,3,4,5,6\n1,2,3,4,5,six\n");
  const auto toml = write("case_bad.toml", R"(
[environment]
density_kgpm3 = 1.225
[cfd.grid]
domain_min_ft = [-80.0, -80.0, -80.0]
domain_max_ft = [80.0, 80.0, 80.0]
core_min_ft = [-40.0, -40.0, -40.0]
core_max_ft = [40.0, 40.0, 40.0]
core_spacing_ft = 8.0
[cfd.numerics]
dt_s = 0.05
[cfd.boundaries]
x_min = "outflow"
x_max = "outflow"
y_min = "outflow"
y_max = "outflow"
z_min = "outflow"
z_max = "outflow"
[sources]
kind = "file"
points_file = ")" + pts.string() + "\"\n");
  try {
    load_case(toml);
    ADD_FAILURE() << "not refused";
  } catch (const pilcfd::config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("sources.points_file"), std::string::npos) << m;
    EXPECT_NE(m.find("case_bad.csv:2: field 6 'six'"), std::string::npos) << m;
  }
}
