#include "pilcfd/common/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using pilcfd::config::ConfigError;
using pilcfd::config::Table;

namespace {

// Runs `f` and returns the ConfigError message it must throw.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return {};
}

}  // namespace

TEST(Config, ReadsTypedValuesWithinRange) {
  auto t = Table::parse(R"(
duration_s = 30
[grid]
core_spacing_ft = 4.0
scheme = "weno5"
sizes = [1, 2.5, 3]
)", "case.toml");
  EXPECT_DOUBLE_EQ(t.number("duration_s", 0, 100), 30.0);
  auto g = t.table("grid");
  EXPECT_DOUBLE_EQ(g.number("core_spacing_ft", 0.5, 10), 4.0);
  EXPECT_EQ(g.choice("scheme", {"weno5", "upwind3"}), "weno5");
  EXPECT_EQ(g.numbers("sizes", 0, 10).size(), 3u);
  EXPECT_DOUBLE_EQ(g.number_or("missing_ft", 7.0, 0, 10), 7.0);
  EXPECT_NO_THROW(t.finish());
}

TEST(Config, OutOfRangeNamesFileKeyAndRange) {
  auto t = Table::parse("[grid]\ncore_spacing_ft = 40.0\n", "case.toml");
  auto msg = error_of([&] { t.table("grid").number("core_spacing_ft", 0.5, 10); });
  EXPECT_NE(msg.find("case.toml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("grid.core_spacing_ft"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0.5, 10]"), std::string::npos) << msg;
}

TEST(Config, WrongTypeAndMissingKeyAreRefused) {
  auto t = Table::parse("a = \"x\"\n", "c.toml");
  EXPECT_NE(error_of([&] { t.number("a", 0, 1); }).find("expected a number"), std::string::npos);
  EXPECT_NE(error_of([&] { t.number("b", 0, 1); }).find("c.toml: b: required key is missing"),
            std::string::npos);
  EXPECT_NE(error_of([&] { t.choice("a", {"y", "z"}); }).find("\"x\" is not one of \"y\", \"z\""),
            std::string::npos);
}

TEST(Config, UnknownKeysAreErrorsIncludingInsideArraysOfTables) {
  auto t = Table::parse(R"(
known = 1
typo_ft = 2
[[box]]
x_ft = 1
colour = "red"
[extra]
a = 1
)", "s.toml");
  t.number("known", 0, 10);
  for (const auto& b : t.tables("box")) {
    b.number("x_ft", 0, 10);
  }
  auto msg = error_of([&] { t.finish(); });
  EXPECT_NE(msg.find("typo_ft"), std::string::npos) << msg;
  EXPECT_NE(msg.find("box[0].colour"), std::string::npos) << msg;
  EXPECT_NE(msg.find("extra"), std::string::npos) << msg;
  // The children of an unknown table are not listed one by one.
  EXPECT_EQ(msg.find("extra.a"), std::string::npos) << msg;
}

TEST(Config, SyntaxErrorAndMissingFileNameTheFile) {
  EXPECT_NE(error_of([] { Table::parse("a = = 1\n", "bad.toml"); }).find("bad.toml:1:"),
            std::string::npos);
  EXPECT_NE(error_of([] { Table::load("/nonexistent/dir/x.toml"); }).find("/nonexistent/dir/x.toml"),
            std::string::npos);
}

TEST(Config, FilePathIsRelativeToTheFile) {
  auto dir = std::filesystem::temp_directory_path() / "pilcfd_config_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "a.toml") << "aircraft = \"../data/uh60a\"\n";
  }
  auto t = Table::load(dir / "a.toml");
  EXPECT_EQ(t.file_path("aircraft"), dir / "../data/uh60a");
  std::filesystem::remove_all(dir);
}

TEST(Config, DelegatedSectionsAreLeftToTheirOwner) {
  auto t = Table::parse("a = 1\n[cfd.grid]\nspacing_ft = 4\n[other]\nb = 2\n", "s.toml");
  t.number("a", 0, 10);
  t.mark_used("cfd");
  auto msg = error_of([&] { t.finish(); });
  EXPECT_EQ(msg.find("cfd"), std::string::npos) << msg;
  EXPECT_NE(msg.find("other"), std::string::npos) << msg;
}
