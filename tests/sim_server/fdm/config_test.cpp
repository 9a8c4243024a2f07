// Bad aircraft input is refused with one message naming file, key or row
// and the allowed range.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "fdm/aircraft/aircraft_config.hpp"
#include "pilcfd/common/config.hpp"
#include "pilcfd/common/units.hpp"
#include "test_support.hpp"

using namespace pilcfd::fdm;
namespace fs = std::filesystem;

namespace {
// A copy of data/uh60a with one edit applied to one file.
fs::path edited_copy(const std::string& tag, const std::string& file, const std::string& from, const std::string& to) {
  const fs::path dir = fs::temp_directory_path() / ("pilcfd_uh60a_" + tag);
  fs::remove_all(dir);
  fs::copy(test::uh60a_dir(), dir);
  std::ifstream in(dir / file);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  text.replace(pos, from.size(), to);
  std::ofstream(dir / file) << text;
  return dir;
}

std::string error_of(const fs::path& dir) {
  try {
    load_aircraft(dir);
  } catch (const pilcfd::config::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(AircraftConfig, LoadsUh60a) {
  const auto& c = test::uh60a();
  EXPECT_EQ(c.name, "UH-60A");
  EXPECT_NEAR(c.main_rotor.radius_m, 8.178, 1e-3);
  EXPECT_NEAR(c.gross_weight_N, pilcfd::units::lbf_to_N(16000.0), 1e-6);
  EXPECT_NEAR(c.main_rotor.blade_flap_inertia_kgm2, 2050.8, 0.5);
  EXPECT_GT(c.main_rotor.hub_body_m.x(), 0.0);  // hub ahead of the CG
  EXPECT_LT(c.main_rotor.hub_body_m.z(), 0.0);  // and above it
  EXPECT_LT(c.tail_rotor.hub_body_m.x(), -9.0);
}

TEST(AircraftConfig, RefusesUnknownKey) {
  const auto m = error_of(edited_copy("unknown", "aircraft.toml", "chord_ft = 1.73", "chord_ft = 1.73\ncord_ft = 1.73"));
  EXPECT_NE(m.find("aircraft.toml"), std::string::npos) << m;
  EXPECT_NE(m.find("main_rotor.cord_ft"), std::string::npos) << m;
}

TEST(AircraftConfig, RefusesOutOfRangeWithTheRange) {
  const auto m = error_of(edited_copy("range", "aircraft.toml", "radius_ft = 26.83", "radius_ft = 260.83"));
  EXPECT_NE(m.find("main_rotor.radius_ft"), std::string::npos) << m;
  EXPECT_NE(m.find("[1, 100]"), std::string::npos) << m;
}

TEST(AircraftConfig, RefusesMissingAndMalformedTables) {
  fs::path dir = edited_copy("missing", "aircraft.toml", "\"lag_damper.csv\"", "\"no_such.csv\"");
  std::string m = error_of(dir);
  EXPECT_NE(m.find("main_rotor.lag_damper_table"), std::string::npos) << m;
  EXPECT_NE(m.find("no_such.csv"), std::string::npos) << m;

  dir = edited_copy("nonmono", "lag_damper.csv", "0.07620,16645.25", "0.05080,16645.25");
  m = error_of(dir);
  EXPECT_NE(m.find("lag_damper.csv"), std::string::npos) << m;
  EXPECT_NE(m.find("strictly increasing"), std::string::npos) << m;

  dir = edited_copy("cell", "fuselage_alpha.csv", "23.58,1.00", "23.58,x1.00");
  m = error_of(dir);
  EXPECT_NE(m.find("fuselage.alpha_table"), std::string::npos) << m;
  EXPECT_NE(m.find("row 14"), std::string::npos) << m;
  EXPECT_NE(m.find("lift_over_q_ft2"), std::string::npos) << m;
}

TEST(AircraftConfig, WeightOverrideRange) {
  AircraftConfig c = test::uh60a();
  EXPECT_THROW(set_gross_weight(c, pilcfd::units::lbf_to_N(30000.0), "--weight-lb"), pilcfd::config::ConfigError);
  try {
    set_gross_weight(c, pilcfd::units::lbf_to_N(5000.0), "--weight-lb");
  } catch (const pilcfd::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("[11000, 22000] lb"), std::string::npos) << e.what();
  }
  set_gross_weight(c, pilcfd::units::lbf_to_N(18000.0), "--weight-lb");
  EXPECT_NEAR(c.body.mass_kg * pilcfd::units::g0_mps2, pilcfd::units::lbf_to_N(18000.0), 1e-6);
}

TEST(AircraftConfig, LoadingsMoveTheCgAndEveryStationWithIt) {
  const AircraftConfig& a = test::uh60a();
  const AircraftConfig b = load_aircraft(test::uh60a_dir(), "public_16400");
  EXPECT_EQ(a.loading, "genhel_16000");
  EXPECT_EQ(b.loading, "public_16400");
  EXPECT_NEAR(b.gross_weight_N, pilcfd::units::lbf_to_N(16400.0), 1e-6);
  EXPECT_NEAR(b.body.inertia_kgm2(0, 0), 5629.0 * pilcfd::units::kgm2_per_slugft2, 1e-6);
  EXPECT_NEAR(b.body.inertia_kgm2(0, 2), -1670.0 * pilcfd::units::kgm2_per_slugft2, 1e-6);
  // CG 2.4 in further aft and 1.0 in lower: the hub is that much further ahead and higher.
  EXPECT_NEAR(b.main_rotor.hub_body_m.x() - a.main_rotor.hub_body_m.x(), 2.4 * 0.0254, 1e-12);
  EXPECT_NEAR(b.main_rotor.hub_body_m.z() - a.main_rotor.hub_body_m.z(), -1.0 * 0.0254, 1e-12);
  EXPECT_NEAR(b.empennage.stab_body_m.x() - a.empennage.stab_body_m.x(), 2.4 * 0.0254, 1e-12);
  // An unknown loading is refused with the names there are.
  try {
    load_aircraft(test::uh60a_dir(), "heavy");
    FAIL() << "no error";
  } catch (const pilcfd::config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("\"heavy\""), std::string::npos) << m;
    EXPECT_NE(m.find("\"public_16400\""), std::string::npos) << m;
  }
}

// Table coverage (data/uh60a/tables.toml, docs/fdm.md "Table coverage"): a
// table cut at a line end still parses, so what it must span comes from the
// folder's description, and absurd entries from its bounds.
namespace {
// A copy of data/uh60a with `file` cut to its first `lines` lines (the header included).
fs::path truncated_copy(const std::string& tag, const std::string& file, std::size_t lines) {
  const fs::path dir = fs::temp_directory_path() / ("pilcfd_uh60a_" + tag);
  fs::remove_all(dir);
  fs::copy(test::uh60a_dir(), dir);
  std::ifstream in(test::uh60a_dir() / file);
  std::string text;
  std::string line;
  for (std::size_t k = 0; k < lines && std::getline(in, line); ++k) {
    text += line + "\n";
  }
  std::ofstream(dir / file) << text;
  return dir;
}
}  // namespace

TEST(TableCoverage, RefusesAStabilatorTableCutToItsFirstRows) {
  const fs::path dir = truncated_copy("stab_cut", "stabilator.csv", 6);  // alpha -90 .. -50 deg
  const std::string m = error_of(dir);
  EXPECT_NE(m.find("stabilator.table"), std::string::npos) << m;
  EXPECT_NE(m.find("stabilator.csv: axis alpha_deg spans [-90, -50] but must span [-90, 90]"), std::string::npos)
      << m;
  EXPECT_NE(m.find("tables.toml"), std::string::npos) << m;
  fs::remove_all(dir);
}

TEST(TableCoverage, RefusesAC81TableCutToMachZeroToPointOne) {
  const fs::path dir = truncated_copy("c81_cut", "sc1095_c81_cl.csv", 3);  // Mach 0 and 0.1
  const std::string m = error_of(dir);
  EXPECT_NE(m.find("main_rotor.airfoil.cl_c81_table"), std::string::npos) << m;
  EXPECT_NE(m.find("sc1095_c81_cl.csv: axis mach spans [0, 0.1] but must span [0, 1]"), std::string::npos) << m;
  fs::remove_all(dir);
}

TEST(TableCoverage, RefusesAnAbsurdEntryByTheTablesBounds) {
  // Line 3 of stabilator.csv: alpha -80 deg, cd 1.161, cl -0.294.
  fs::path dir = edited_copy("stab_1e308", "stabilator.csv", "-80.0,1.161,-0.294", "-80.0,1.161,1e308");
  std::string m = error_of(dir);
  EXPECT_NE(m.find("stabilator.csv: row 3, column \"cl\": 1e+308 is outside [-5, 5]"), std::string::npos) << m;
  EXPECT_NE(m.find("stabilator.csv.cl.within"), std::string::npos) << m;
  fs::remove_all(dir);
  // The same in a C81 grid: a cell names its row and its column.
  dir = edited_copy("c81_1e308", "sc1095_c81_cd.csv", "0.0000,0.7014,", "0.0000,1e308,");
  m = error_of(dir);
  EXPECT_NE(m.find("sc1095_c81_cd.csv: row 2, column \"-32.0000\" (cd): 1e+308 is outside [0, 5]"),
            std::string::npos)
      << m;
  fs::remove_all(dir);
}

TEST(TableCoverage, EveryTableNeedsAnEntryAndEveryEntryATable) {
  // aircraft.toml names a table the description does not cover.
  fs::path dir = edited_copy("no_entry", "tables.toml", "[\"fin_q_ratio.csv\"]", "[\"fin_q_ratio_old.csv\"]");
  std::string m = error_of(dir);
  EXPECT_NE(m.find("tables.toml: fin_q_ratio.csv: required key is missing"), std::string::npos) << m;
  fs::remove_all(dir);
  // An axis without its span.
  dir = edited_copy("no_span", "tables.toml", "beta_deg = { must_span = [-30.0, 30.0], within",
                    "beta_deg = { within");
  m = error_of(dir);
  EXPECT_NE(m.find("fin_q_ratio.csv.beta_deg.must_span: required key is missing"), std::string::npos) << m;
  fs::remove_all(dir);
}
