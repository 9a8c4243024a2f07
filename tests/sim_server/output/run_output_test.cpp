// The run folder's writer alone (sim_server/output/run_output.hpp): a
// finished or failed run leaves timeseries.csv (whole rows, up to the last
// step) and summary.json, which names it and says how it ended; an abandoned
// one (and one whose summary cannot be written) its live
// timeseries.csv.partial of whole rows and no summary.
#include <gtest/gtest.h>

#include <filesystem>
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "run_output.hpp"

namespace fs = std::filesystem;
using namespace pilcfd::scenario;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("pilcfd_run_output_" + name);
  fs::remove_all(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Everything in `dir`, by name.
std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// Every line of a time history: the header, then rows of all its columns.
void expect_whole_rows(const std::string& csv, std::size_t rows) {
  std::istringstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, timeseries_header());
  const auto columns = std::count(line.begin(), line.end(), ',');
  std::size_t n = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << "row " << n << ": " << line;
    ++n;
  }
  EXPECT_EQ(n, rows);
  EXPECT_TRUE(csv.empty() || csv.back() == '\n');
}

StepRecord row_at(double t_s) {
  StepRecord r;
  r.t_s = t_s;
  return r;
}

}  // namespace

TEST(RunOutput, AFinishedRunLeavesItsTwoFilesAndNothingElse) {
  const fs::path d = fresh_dir("finished");
  fs::create_directories(d);
  {
    RunOutput out(d);
    EXPECT_TRUE(fs::exists(d / "timeseries.csv.partial"));  // the live stream a reader may follow
    out.write_row(row_at(0.01), 1e-4);
    out.finish({{"passed", true}});
  }
  EXPECT_EQ(names_in(d), (std::set<std::string>{"summary.json", "timeseries.csv"}));
  const std::string csv = read(d / "timeseries.csv");
  expect_whole_rows(csv, 1);
  EXPECT_EQ(csv.substr(csv.find('\n') + 1, 10), "0.01,freez");
  const auto j = nlohmann::json::parse(read(d / "summary.json"));
  EXPECT_TRUE(j["passed"].get<bool>());
  EXPECT_EQ(j["timeseries"]["file"].get<std::string>(), "timeseries.csv");
  EXPECT_EQ(j["timeseries"]["rows"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(j["timeseries"]["last_t_s"].get<double>(), 0.01);
}

// Issue 17: an interrupted or failed run keeps what it flew.
TEST(RunOutput, AFailedRunKeepsItsTimeHistoryAndASummaryThatSaysWhy) {
  const fs::path d = fresh_dir("failed");
  fs::create_directories(d);
  {
    RunOutput out(d);
    out.write_row(row_at(0.01), 0.0);
    out.write_row(row_at(0.02), 0.0);
    out.fail("the CFD went away", {{"passed", true}, {"duration_s", 0.02}});
  }
  EXPECT_EQ(names_in(d), (std::set<std::string>{"summary.json", "timeseries.csv"}));
  expect_whole_rows(read(d / "timeseries.csv"), 2);
  const auto j = nlohmann::json::parse(read(d / "summary.json"));
  EXPECT_FALSE(j["passed"].get<bool>());
  EXPECT_EQ(j["error"].get<std::string>(), "the CFD went away");
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 0.02);
  EXPECT_EQ(j["timeseries"]["rows"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(j["timeseries"]["last_t_s"].get<double>(), 0.02);
}

// The live file holds whole rows once flushed; one that never records its
// end (no finish, no fail) stays under its live name, whole rows only, and
// no summary.json claims anything.
TEST(RunOutput, FlushedRowsAreInTheLiveFileAndAnAbandonedRunKeepsThem) {
  const fs::path d = fresh_dir("abandoned");
  fs::create_directories(d);
  {
    RunOutput out(d);
    for (int i = 1; i <= 50; ++i) out.write_row(row_at(0.01 * i), 0.0);
    out.flush();
    expect_whole_rows(read(d / "timeseries.csv.partial"), 50);
    out.write_row(row_at(0.51), 0.0);
    EXPECT_EQ(out.rows(), 51u);
  }  // neither finished nor failed (an exception unwound past it)
  EXPECT_EQ(names_in(d), (std::set<std::string>{"timeseries.csv.partial"}));
  expect_whole_rows(read(d / "timeseries.csv.partial"), 51);
}

// A time history summary.json cannot describe (the disk is full) stays
// timeseries.csv.partial, cut back to whole rows; no summary.json, and the
// error says where the data is.
TEST(RunOutput, AFullDiskLeavesWholeRowsUnderTheLiveNameAndNoSummary) {
  const fs::path d = fresh_dir("full_disk");
  fs::create_directories(d);
  if (std::system(("mount -t tmpfs -o size=64k tmpfs " + d.string() + " 2>/dev/null").c_str()) != 0) {
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): the full-disk case is not checked";
  }
  struct Unmount {
    fs::path d;
    ~Unmount() { std::system(("umount " + d.string()).c_str()); }
  } unmount{d};
  std::string error;
  std::uint64_t rows = 0;
  {
    RunOutput out(d);
    try {
      for (int i = 1; i <= 3000; ++i) {
        out.write_row(row_at(0.01 * i), 0.0);
        if (i % 100 == 0) out.flush();
      }
      FAIL() << "64 kB took 3000 rows";
    } catch (const RunOutputError& e) {
      EXPECT_NE(std::string(e.what()).find("timeseries.csv.partial: write failed"), std::string::npos) << e.what();
    }
    rows = out.rows();
    EXPECT_GT(rows, 0u);
    try {
      out.fail("the disk is full", {{"passed", true}, {"scenario", std::string(8000, 'x')}});
    } catch (const RunOutputError& e) {
      error = e.what();
    }
  }
  EXPECT_NE(error.find("no summary.json was written"), std::string::npos) << error;
  EXPECT_NE(error.find("timeseries.csv.partial"), std::string::npos) << error;
  EXPECT_EQ(names_in(d), (std::set<std::string>{"timeseries.csv.partial"}));
  expect_whole_rows(read(d / "timeseries.csv.partial"), rows);
}
