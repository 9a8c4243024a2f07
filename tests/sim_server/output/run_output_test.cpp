// The run folder's writer alone (sim_server/output/run_output.hpp): a
// finished run leaves timeseries.csv and summary.json and nothing
// half-written; a failed or abandoned one leaves no time history, and a
// failed one a summary.json that says why.
#include <gtest/gtest.h>

#include <filesystem>
#include <algorithm>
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

}  // namespace

TEST(RunOutput, AFinishedRunLeavesItsTwoFilesAndNothingElse) {
  const fs::path d = fresh_dir("finished");
  {
    RunOutput out(d);
    EXPECT_TRUE(fs::exists(d / "timeseries.csv.partial"));  // the live stream a reader may follow
    StepRecord r;
    r.t_s = 0.01;
    out.write_row(r, 1e-4);
    out.finish({{"passed", true}});
  }
  EXPECT_EQ(names_in(d), (std::set<std::string>{"summary.json", "timeseries.csv"}));
  const std::string csv = read(d / "timeseries.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), timeseries_header());
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2);
  EXPECT_EQ(csv.substr(csv.find('\n') + 1, 10), "0.01,freez");
  EXPECT_TRUE(nlohmann::json::parse(read(d / "summary.json"))["passed"].get<bool>());
}

TEST(RunOutput, AFailedRunLeavesOnlyASummaryThatSaysWhy) {
  const fs::path d = fresh_dir("failed");
  {
    RunOutput out(d);
    out.write_row(StepRecord{}, 0.0);
    out.fail("the CFD went away", {{"passed", true}, {"duration_s", 1.5}});
  }
  EXPECT_EQ(names_in(d), (std::set<std::string>{"summary.json"}));
  const auto j = nlohmann::json::parse(read(d / "summary.json"));
  EXPECT_FALSE(j["passed"].get<bool>());
  EXPECT_EQ(j["error"].get<std::string>(), "the CFD went away");
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 1.5);
}

TEST(RunOutput, AnAbandonedRunLeavesNothing) {
  const fs::path d = fresh_dir("abandoned");
  {
    RunOutput out(d);
    out.write_row(StepRecord{}, 0.0);
  }  // neither finished nor failed (an exception unwound past it)
  EXPECT_TRUE(names_in(d).empty());
}
