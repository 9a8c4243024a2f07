// The launcher's stall watch (sim_server/launcher/stopping.hpp) on a real
// child process: a child that runs but whose progress file stops growing is
// reported as "no_progress" once the no-progress time has passed; one whose
// file keeps growing is not; a stopped child is reported as "stopped" only.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "stopping.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using pilcfd::launcher::Child;
using pilcfd::launcher::StallWatch;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::path(::testing::TempDir()) / ("pilcfd_stall_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void append(const fs::path& f, const std::string& row) { std::ofstream(f, std::ios::app) << row << "\n"; }

// Polls for `seconds` (every 100 ms), calling `each` before each poll.
template <class F>
void poll_for(StallWatch& w, double seconds, F each) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    each();
    w.poll();
    std::this_thread::sleep_for(100ms);
  }
}

}  // namespace

TEST(StallWatch, AChildWhoseProgressFileStopsGrowingIsReportedAsNoProgress) {
  const fs::path d = fresh_dir("quiet");
  Child sim("sim", {"sleep", "30"}, d / "sim.log", std::nullopt);
  const fs::path rows = d / "timeseries.csv.partial";
  StallWatch w({&sim}, 2.0);
  w.watch_progress(&sim, rows);
  poll_for(w, 1.5, [] {});
  EXPECT_TRUE(w.record().empty()) << "no file yet (the sim trims first): no stall";
  append(rows, "t_s,phase");
  poll_for(w, 1.5, [] {});
  EXPECT_TRUE(w.record().empty()) << "1.5 s without growth is below the 2 s no-progress time";
  poll_for(w, 2.0, [] {});
  const auto r = w.record();
  ASSERT_EQ(r.size(), 1u) << r.dump(2);
  EXPECT_EQ(r[0]["process"], "sim");
  EXPECT_EQ(r[0]["kind"], "no_progress");
  EXPECT_EQ(r[0]["pids"][0].get<int>(), sim.pid());
  EXPECT_GE(r[0]["for_s"].get<double>(), 2.0);
  // It grows again: the stall is over and stays in the record, once.
  append(rows, "0.01,freeze");
  poll_for(w, 1.5, [] {});
  EXPECT_EQ(w.record().size(), 1u);
  sim.signal_group(SIGKILL);
  while (!sim.reap()) std::this_thread::sleep_for(10ms);
}

TEST(StallWatch, AChildThatKeepsWritingIsNoStall) {
  const fs::path d = fresh_dir("busy");
  Child sim("sim", {"sleep", "30"}, d / "sim.log", std::nullopt);
  const fs::path rows = d / "timeseries.csv.partial";
  StallWatch w({&sim}, 1.0);
  w.watch_progress(&sim, rows);
  int k = 0;
  poll_for(w, 3.0, [&] { append(rows, std::to_string(++k)); });
  EXPECT_TRUE(w.record().empty()) << w.record().dump(2);
  sim.signal_group(SIGKILL);
  while (!sim.reap()) std::this_thread::sleep_for(10ms);
}

TEST(StallWatch, AStoppedChildIsReportedAsStoppedNotAsNoProgress) {
  const fs::path d = fresh_dir("stopped");
  Child sim("sim", {"sleep", "30"}, d / "sim.log", std::nullopt);
  const fs::path rows = d / "timeseries.csv.partial";
  append(rows, "t_s,phase");
  StallWatch w({&sim}, 1.0);
  w.watch_progress(&sim, rows);
  ASSERT_EQ(kill(sim.pid(), SIGSTOP), 0);
  poll_for(w, 7.0, [] {});
  const auto r = w.record();
  ASSERT_EQ(r.size(), 1u) << r.dump(2);
  EXPECT_EQ(r[0]["kind"], "stopped");
  kill(sim.pid(), SIGCONT);
  sim.signal_group(SIGKILL);
  while (!sim.reap()) std::this_thread::sleep_for(10ms);
}
