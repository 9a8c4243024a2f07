#pragma once
// How `pilcfd run` ends its children, so that the launcher always ends
// (docs/launcher.md, "Stopping a run"):
//
//   - a first SIGINT asks: the sim gets SIGTERM (it ends its flight at the
//     step, writes its outputs and sends CMD_STOP to the CFD) and
//     k_stop_grace_s to end;
//   - a second SIGINT, a SIGTERM, or the CFD side failing before the flight
//     began (the sim still waits for its bridge) orders: every child's
//     process group gets SIGTERM now and k_kill_grace_s to end;
//   - past the grace, every child still running is killed: SIGKILL to its
//     process group (mpirun and its ranks, the monitor, the sim).
// Each SIGTERM is followed by SIGCONT, so that a stopped child (SIGSTOP, a
// debugger) can act on it. The signals are read from pilcfd::process's stop
// flag, which the launcher installs for SIGINT and SIGTERM.
//
// A stalled child is reported, not stopped: one whose process group has a
// member stopped (state T: SIGSTOP or a debugger) for k_stall_report_s, or
// one that runs but makes no progress: its progress file (the sim's live
// time history, which it flushes at least once a second while it flies)
// has not grown for k_no_progress_report_s. A lockstep run may be paused in
// a debugger and must fly the same; the user ends a stalled run with Ctrl-C.

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "children.hpp"

namespace pilcfd::launcher {

inline constexpr double k_stop_grace_s = 30.0;
inline constexpr double k_kill_grace_s = 5.0;
inline constexpr double k_stall_report_s = 5.0;
inline constexpr double k_no_progress_report_s = 10.0;

class Stopping {
 public:
  // `children`: every child of the run (null entries allowed); `first`: the
  // one a first SIGINT asks to stop (the sim, or the airwake CFD).
  Stopping(std::vector<Child*> children, Child* first);

  // Reads the stop flag and sends what is due; call once per loop turn.
  void poll();
  // Orders the run to stop now (the CFD side failed before the flight began).
  void order(const std::string& why);

  // The first stop signal received (0: none).
  int signal() const { return m_signal; }
  // True once a signal came or the run was ordered to stop.
  bool stopping() const { return m_signal != 0 || m_ordered; }
  // True when a child had to be killed after its grace.
  bool killed() const { return m_killed; }

 private:
  void terminate(Child* c) const;
  std::vector<Child*> m_children;
  Child* m_first;
  int m_signal = 0;
  bool m_ordered = false;
  bool m_escalated = false;
  bool m_killed = false;
  std::optional<std::chrono::steady_clock::time_point> m_kill_at;
};

// Watches the children for stopped members, and a child given a progress
// file for a file that stops growing, and reports each stall once on stderr;
// its record goes into summary.json ("stalls").
class StallWatch {
 public:
  explicit StallWatch(std::vector<Child*> children, double no_progress_report_s = k_no_progress_report_s)
      : m_children(std::move(children)), m_no_progress_s(no_progress_report_s) {}
  // Reports `child` when `file` exists and has not grown for the no-progress
  // time while the child runs (a file not there yet, or gone, is no stall:
  // the sim trims before it streams, and renames the file when it ends).
  void watch_progress(const Child* child, std::filesystem::path file);
  // Call once per loop turn; looks at /proc and the files at most once a second.
  void poll();
  // [{process, kind ("stopped" | "no_progress"), pids, for_s}] of every
  // stall seen (empty: none).
  nlohmann::json record() const;

 private:
  struct Stall {
    std::string process;
    std::string kind;
    std::vector<pid_t> pids;
    std::chrono::steady_clock::time_point since;
    std::chrono::steady_clock::time_point last_seen;
    bool reported = false;
    bool over = false;
  };
  struct Progress {
    const Child* child;
    std::filesystem::path file;
    std::uintmax_t size = 0;
    std::optional<std::chrono::steady_clock::time_point> grew_at;
  };
  Stall* open_stall(const std::string& process, const std::string& kind);
  void poll_progress(std::chrono::steady_clock::time_point now);
  std::vector<Child*> m_children;
  double m_no_progress_s;
  std::vector<Progress> m_progress;
  std::vector<Stall> m_stalls;
  std::chrono::steady_clock::time_point m_last_look{};
};

// Runs one child alone to its end: its output pumped, Ctrl-C or SIGTERM
// passed on to it (Stopping, the child its own "sim"), a stall reported
// (StallWatch). Returns the stop signal received, 0 when none. The airwake
// build and the warm-up of a coupled CFD run their solver so.
int run_alone_to_end(Child& child);

}  // namespace pilcfd::launcher
