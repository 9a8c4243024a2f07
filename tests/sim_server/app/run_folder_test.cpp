// The run folder of pilcfd-sim run as a user and a script see it
// (docs/run-folder.md): a folder that holds an earlier run is refused unless
// --overwrite, scenario names cannot leave runs/, a run stopped by SIGINT or
// SIGTERM keeps its time history up to the last step (signals sent by PID to
// the process this test started), a full disk leaves no summary.json and
// says where the data is, and "passed" is false whenever the exit status is
// not 0.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include "text_files.hpp"

using pilcfd::test::read_text;
using pilcfd::test::shell;

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("pilcfd_run_folder_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

nlohmann::json summary(const fs::path& dir) { return nlohmann::json::parse(read_text(dir / "summary.json")); }

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

int sim(const std::string& args, std::string* out = nullptr) { return shell(std::string(PILCFD_SIM) + " " + args, out); }

std::string scenario(const std::string& name) { return std::string(PILCFD_SCENARIOS) + "/" + name; }

// hover_hold.toml with `from` replaced by `to` (and its data path made
// absolute), written to `file`.
void write_variant(const fs::path& file, const std::string& from, const std::string& to) {
  std::string t = read_text(scenario("hover_hold.toml"));
  t.replace(t.find("../data/uh60a"), 13, std::string(PILCFD_SCENARIOS) + "/../data/uh60a");
  const auto at = t.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  t.replace(at, from.size(), to);
  std::ofstream(file) << t;
}

// The rows of a time history: each line after the header, checked whole
// (as many columns as the header) and in step order (t = 0.01, 0.02, ...).
std::size_t whole_rows(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  if (!std::getline(in, line)) return 0;
  const auto columns = std::count(line.begin(), line.end(), ',');
  EXPECT_GT(columns, 20);
  std::size_t n = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << "row " << n << " is not whole: " << line;
    EXPECT_NEAR(std::stod(line.substr(0, line.find(','))), 0.01 * static_cast<double>(n + 1), 1e-9) << "row " << n;
    ++n;
  }
  EXPECT_TRUE(csv.empty() || csv.back() == '\n') << "the file ends in a part of a row";
  return n;
}

class RunFolder : public ::testing::Test {
 protected:
  void SetUp() override { setenv("PILCFD_DDS_DOMAIN", std::to_string(1 + (getpid() + 31) % 200).c_str(), 1); }
};

}  // namespace

// Issue 17: a second run into --out merged into the first one's folder.
TEST_F(RunFolder, AFolderHoldingAnEarlierRunIsRefusedUnlessOverwrite) {
  const fs::path work = fresh("earlier");
  const fs::path out = work / "run";
  std::string log;
  ASSERT_EQ(sim("run " + scenario("hover_hold.toml") + " --out " + out.string(), &log), 0) << log;
  const std::string first = read_text(out / "summary.json");
  // Refused before anything is flown; the folder is left as it was.
  EXPECT_EQ(sim("run " + scenario("hover_hold.toml") + " --out " + out.string(), &log), 2) << log;
  EXPECT_NE(log.find(out.string()), std::string::npos) << log;
  EXPECT_NE(log.find("--overwrite"), std::string::npos) << log;
  EXPECT_EQ(read_text(out / "summary.json"), first);
  // --overwrite clears it: a failing run (a check it cannot meet) leaves
  // only its own files, and its summary says it failed.
  std::ofstream(out / "left_over.txt") << "from an earlier run\n";
  write_variant(work / "tight.toml", "max = 5", "max = 0.001");
  const int rc = sim("run " + (work / "tight.toml").string() + " --out " + out.string() + " --overwrite", &log);
  EXPECT_EQ(rc, 1) << log;
  EXPECT_EQ(names_in(out), (std::set<std::string>{"summary.json", "timeseries.csv"}));
  const auto s = summary(out);
  EXPECT_FALSE(s["passed"].get<bool>());
  EXPECT_EQ(s["scenario"]["file"].get<std::string>(), (work / "tight.toml").string());
  EXPECT_EQ(s["timeseries"]["rows"].get<std::size_t>(), whole_rows(read_text(out / "timeseries.csv")));
  EXPECT_EQ(s["timeseries"]["rows"].get<std::size_t>(), 3000u);
}

// The default folder runs/<name> follows the same rule: running the same
// scenario twice without --out is refused with the hint.
TEST_F(RunFolder, TheDefaultFolderIsRefusedTheSecondTime) {
  const fs::path work = fresh("default");
  const std::string cmd = "cd " + work.string() + " && " + PILCFD_SIM + " run " + scenario("hover_hold.toml");
  std::string log;
  ASSERT_EQ(shell(cmd, &log), 0) << log;
  EXPECT_TRUE(fs::exists(work / "runs" / "hover_hold" / "summary.json"));
  EXPECT_EQ(shell(cmd, &log), 2) << log;
  EXPECT_NE(log.find("runs/hover_hold"), std::string::npos) << log;
  EXPECT_NE(log.find("--overwrite"), std::string::npos) << log;
  EXPECT_EQ(shell(cmd + " --overwrite", &log), 0) << log;
}

TEST_F(RunFolder, TwoScenariosOfOneNameInOneCallAreRefusedBeforeAnythingIsFlown) {
  const fs::path work = fresh("same_name");
  std::string log;
  EXPECT_EQ(sim("run " + scenario("hover_hold.toml") + " " + scenario("hover_hold.toml") + " --out " +
                    (work / "both").string(),
                &log),
            2)
      << log;
  EXPECT_NE(log.find("two scenarios are named \"hover_hold\""), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(work / "both"));
}

// A name is the run folder's: one that would write outside runs/ is refused
// by the scenario reader, naming the key.
TEST_F(RunFolder, ANameThatLeavesTheRunsFolderIsRefused) {
  const fs::path work = fresh("names");
  fs::create_directories(work / "cwd");
  int i = 0;
  for (const char* name : {"", "..", "../escape", "a/b", "/tmp/abs", "a\\\\b"}) {
    const fs::path file = work / ("bad_name_" + std::to_string(i++) + ".toml");
    write_variant(file, "name = \"hover_hold\"", std::string("name = \"") + name + "\"");
    std::string log;
    EXPECT_EQ(shell("cd " + (work / "cwd").string() + " && " + PILCFD_SIM + " run " + file.string(), &log), 2)
        << name << ": " << log;
    EXPECT_NE(log.find(file.string() + ": name:"), std::string::npos) << name << ": " << log;
    EXPECT_NE(log.find("not a plain folder name"), std::string::npos) << name << ": " << log;
  }
  EXPECT_TRUE(fs::is_empty(work / "cwd")) << "nothing written for a refused name";
  EXPECT_FALSE(fs::exists(work / "escape"));
  EXPECT_FALSE(fs::exists(work / "a"));
}

// Issue 17: `pilcfd-sim run piloted_hover.toml --pace realtime`, then SIGTERM,
// left only summary.json. The time history streams as whole rows at least
// once a second and is kept up to the last step, with its row count in the
// summary.
class Interrupted : public RunFolder, public ::testing::WithParamInterface<int> {};

TEST_P(Interrupted, APacedRunKeepsEveryRowUpToItsLastStep) {
  const int sig = GetParam();
  const fs::path work = fresh(std::string("signal_") + std::to_string(sig));
  const fs::path out = work / "run";
  const std::string exe = PILCFD_SIM, sc = scenario("piloted_hover.toml"), out_s = out.string();
  const std::string log_file = (work / "sim.log").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    execl(exe.c_str(), exe.c_str(), "run", sc.c_str(), "--pace", "realtime", "--out", out_s.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // The live file: whole rows reach it while the run flies.
  std::size_t live_rows = 0;
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < until && live_rows < 150) {
    std::this_thread::sleep_for(200ms);
    if (fs::exists(out / "timeseries.csv.partial")) live_rows = whole_rows(read_text(out / "timeseries.csv.partial"));
  }
  EXPECT_GE(live_rows, 150u) << "no flushed rows after 20 s: " << read_text(log_file);
  EXPECT_EQ(kill(pid, sig), 0);
  int status = 0;
  pid_t done = 0;
  for (int i = 0; i < 200 && done == 0; ++i) {
    done = waitpid(pid, &status, WNOHANG);
    if (done == 0) std::this_thread::sleep_for(50ms);
  }
  if (done == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    FAIL() << "pilcfd-sim did not end within 10 s of the signal";
  }
  ASSERT_TRUE(WIFEXITED(status)) << read_text(log_file);
  EXPECT_EQ(WEXITSTATUS(status), 4) << read_text(log_file);
  EXPECT_EQ(names_in(out), (std::set<std::string>{"summary.json", "timeseries.csv"}));
  const auto s = summary(out);
  EXPECT_FALSE(s["passed"].get<bool>());
  EXPECT_NE(s["error"].get<std::string>().find(sig == SIGINT ? "SIGINT" : "SIGTERM"), std::string::npos) << s["error"];
  const std::size_t rows = whole_rows(read_text(out / "timeseries.csv"));
  EXPECT_GE(rows, live_rows);
  EXPECT_EQ(s["timeseries"]["file"].get<std::string>(), "timeseries.csv");
  EXPECT_EQ(s["timeseries"]["rows"].get<std::size_t>(), rows);
  EXPECT_NEAR(s["timeseries"]["last_t_s"].get<double>(), 0.01 * static_cast<double>(rows), 1e-9);
  EXPECT_NEAR(s["duration_s"].get<double>(), 0.01 * static_cast<double>(rows), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(SigintAndSigterm, Interrupted, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& p) { return p.param == SIGINT ? "SIGINT" : "SIGTERM"; });

// Issue 17: on a full disk pilcfd-sim left timeseries.csv.partial (a part of
// a row at its end) and no summary. Now: whole rows, no summary.json and no
// temporary, and stderr says so and where the data is; exit status 2.
TEST_F(RunFolder, AFullDiskLeavesNoSummaryAndSaysWhereTheDataIs) {
  const fs::path disk = fresh("full_disk") / "disk";
  fs::create_directories(disk);
  if (shell("mount -t tmpfs -o size=64k tmpfs " + disk.string()) != 0) {
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): the full-disk case is not checked";
  }
  struct Unmount {
    fs::path d;
    ~Unmount() { shell("umount " + d.string()); }
  } unmount{disk};
  const fs::path out = disk / "run";
  std::string log;
  EXPECT_EQ(sim("run " + scenario("hover_hold.toml") + " --out " + out.string(), &log), 2) << log;
  EXPECT_EQ(names_in(out), (std::set<std::string>{"timeseries.csv.partial"})) << log;
  EXPECT_NE(log.find("No space left on device"), std::string::npos) << log;
  EXPECT_NE(log.find("no summary.json was written"), std::string::npos) << log;
  EXPECT_NE(log.find((out / "timeseries.csv.partial").string()), std::string::npos) << log;
  EXPECT_GT(whole_rows(read_text(out / "timeseries.csv.partial")), 0u);
}

// --plots: a plotting script that fails makes the run fail (exit 5), and
// the summary, written again last, says so.
TEST_F(RunFolder, FailedPlotsMakeAFailedRun) {
  if (shell("/usr/bin/python3 -c 'import numpy'") != 0) GTEST_SKIP() << "/usr/bin/python3 has no numpy here";
  const fs::path work = fresh("plots_fail");
  // A matplotlib that imports but has no pyplot: the script fails.
  fs::create_directories(work / "fake" / "matplotlib");
  std::ofstream(work / "fake" / "matplotlib" / "__init__.py") << "# no pyplot here\n";
  std::string log;
  const int rc = shell("env PYTHONPATH=" + (work / "fake").string() + " " + PILCFD_SIM + " run " +
                           scenario("hover_hold.toml") + " --out " + (work / "run").string() + " --plots",
                       &log);
  EXPECT_EQ(rc, 5) << log;
  const auto s = summary(work / "run");
  EXPECT_FALSE(s["passed"].get<bool>());
  EXPECT_EQ(s["plots"]["outcome"].get<std::string>(), "failed");
  EXPECT_NE(s["error"].get<std::string>().find("plotting failed"), std::string::npos) << s["error"];
}
