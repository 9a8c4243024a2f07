#pragma once
// The launcher's child processes: each started in a process group of its
// own (so a signal reaches it and everything it started, e.g. mpirun's
// ranks), its stdout and stderr on one pipe that the launcher copies line by
// line into a log file and, optionally, to its own stdout, and reaped with
// wait4 so its CPU seconds (and its waited-for descendants') are known.
// Its progress lines (pilcfd/common/progress.hpp: the solver's) are
// relayed for people (relay_line): a bar redrawn in place when the
// launcher's stdout is a terminal, a plain line otherwise; the log file
// keeps them as they came.
// If the launcher dies, the kernel sends each child SIGTERM (PR_SET_PDEATHSIG),
// so nothing is left running.

#include <sys/resource.h>
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace pilcfd::launcher {

// What the launcher's stdout shows for a child's `line`, echoed with
// `prefix`. A progress line (progress::parse_line) in human form: on a
// terminal the bar, from '\r' and without a newline until the final one
// (`bar_open` says whether a bar is left unended); otherwise one line. Any
// other line as it is, on a terminal from '\r' and a clear to the end of
// the line (over any bar on it).
std::string relay_line(const std::string& prefix, const std::string& line, bool terminal, bool& bar_open);

class Child {
 public:
  // Starts `argv` (argv[0] a path or a name on PATH) with `env_extra`
  // ("NAME=value") added to the environment. `echo_prefix`: copy its lines
  // to stdout with this prefix (nullopt: log file only). `hold_stdin`: its
  // stdin is a pipe the launcher holds open until it ends (an agent such as
  // ssh whose remote command stops when its stdin closes, hosts.hpp);
  // otherwise it inherits the launcher's.
  Child(std::string name, std::vector<std::string> argv, const std::filesystem::path& log_file,
        std::optional<std::string> echo_prefix, const std::vector<std::string>& env_extra = {},
        bool hold_stdin = false);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  const std::string& name() const { return m_name; }
  pid_t pid() const { return m_pid; }
  int output_fd() const { return m_fd; }
  // Reads what is available (call when poll says so); false at end of file.
  bool pump();
  // Reaps the child if it has ended; true once ended.
  bool reap();
  bool ended() const { return m_ended; }
  // Exit status (128 + signal when killed), valid once ended.
  int status() const { return m_status; }
  std::string status_text() const;
  // User + system CPU seconds of the child and its waited-for descendants.
  double cpu_s() const { return m_cpu_s; }
  // Sends `sig` to the child's process group; with hold_stdin, SIGTERM,
  // SIGINT and SIGHUP close its stdin instead, and only SIGKILL is sent.
  void signal_group(int sig);
  // The members of its process group left once the child itself has ended
  // (mpirun's ranks, when it was killed): whether any is, and `sig` to them.
  bool group_left() const;
  void signal_group_left(int sig) const;
  // The members of the child's process group that are stopped (state T or
  // t in /proc: SIGSTOP, a debugger); empty once ended.
  std::vector<pid_t> stopped_members() const;
  std::chrono::steady_clock::time_point started() const { return m_started; }

 private:
  void line(const std::string& l);
  void end_bar();
  std::string m_name;
  pid_t m_pid = -1;
  int m_fd = -1;
  int m_stdin_fd = -1;  // the write end of its stdin (hold_stdin)
  bool m_hold_stdin = false;
  std::ofstream m_log;
  std::optional<std::string> m_echo;
  std::string m_buf;
  bool m_terminal = false;  // the launcher's stdout is a terminal
  bool m_bar_open = false;
  bool m_ended = false;
  int m_status = -1;
  double m_cpu_s = 0.0;
  std::chrono::steady_clock::time_point m_started;
};

// Sleeps in poll() up to `timeout` for output of any child, copies it, and
// reaps those that ended.
void pump_all(std::vector<Child*> children, std::chrono::milliseconds timeout);

}  // namespace pilcfd::launcher
