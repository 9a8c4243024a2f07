#pragma once
// Child processes of the coupling bench: the MPMD job (mpirun with the
// bridge and the solver ranks, or the solver alone for the file exchange),
// started with its output in a log file, waited for with a sleep, and the
// processes mpirun started, found through /proc (for the fault test: kill a
// solver rank, then check that nothing of the job is left running).

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pilcfd::cfd {

class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& log);
  ~ChildProcess();  // kills (SIGKILL) and reaps a child still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  pid_t pid() const { return m_pid; }
  // Exit status (128 + signal for a signal), or nothing if still running
  // after `timeout` (polled every 20 ms).
  std::optional<int> wait(std::chrono::milliseconds timeout);

 private:
  pid_t m_pid = -1;
  bool m_reaped = false;
};

struct JobProcess {
  pid_t pid = 0;
  std::string name;  // /proc/PID/comm
  int world_rank = -1;  // OMPI_COMM_WORLD_RANK
};

// The processes whose parent is `parent` (mpirun starts the local ranks itself).
std::vector<JobProcess> children_of(pid_t parent);
// Running (not gone, not a zombie).
bool running(pid_t pid);

}  // namespace pilcfd::cfd
