#pragma once
// Starts a program (by default the net_peer program) as a child process with its stdout on a pipe,
// waits for its "ready" line, and collects its exit status and result line.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <sstream>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace pilcfd::test {

class PeerProcess {
 public:
#ifdef PILCFD_NET_PEER
  // Starts net_peer (PILCFD_NET_PEER, set by CMake for the net tests) with `args`.
  explicit PeerProcess(std::vector<std::string> args) : PeerProcess(PILCFD_NET_PEER, std::move(args)) {}
#endif
  // Starts any program with `args`.
  PeerProcess(std::string exe, std::vector<std::string> args) {
    int fds[2];
    if (pipe(fds) != 0) {
      throw std::runtime_error("pipe failed");
    }
    m_pid = fork();
    if (m_pid < 0) {
      throw std::runtime_error("fork failed");
    }
    if (m_pid == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      close(fds[1]);
      std::vector<char*> argv;
      argv.push_back(exe.data());
      for (auto& a : args) {
        argv.push_back(a.data());
      }
      argv.push_back(nullptr);
      execv(exe.c_str(), argv.data());
      _exit(127);
    }
    close(fds[1]);
    m_out = fds[0];
  }
  ~PeerProcess() {
    if (m_pid > 0 && !m_reaped) {
      kill(m_pid, SIGKILL);
      waitpid(m_pid, nullptr, 0);
    }
    if (m_out >= 0) {
      close(m_out);
    }
  }
  PeerProcess(const PeerProcess&) = delete;
  PeerProcess& operator=(const PeerProcess&) = delete;

  // Reads lines until one equals `line` or the timeout passes.
  bool wait_for_line(const std::string& line, std::chrono::milliseconds timeout) {
    auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      auto pos = m_buffer.find('\n');
      while (pos != std::string::npos) {
        std::string l = m_buffer.substr(0, pos);
        m_buffer.erase(0, pos + 1);
        if (l == line) {
          return true;
        }
        m_lines.push_back(l);
        pos = m_buffer.find('\n');
      }
      if (!read_some(50)) {
        if (m_eof) return false;
      }
    }
    return false;
  }

  // Waits for exit; returns the exit status (or -1 on timeout; the
  // destructor kills a process still running).
  int wait_exit(std::chrono::milliseconds timeout) {
    auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (exited()) return m_status;
      read_some(20);
    }
    return exited() ? m_status : -1;
  }

  // True once the process has ended (then reaped: wait_exit returns its status at once).
  bool exited() {
    if (m_reaped) return true;
    int status = 0;
    if (waitpid(m_pid, &status, WNOHANG) != m_pid) return false;
    m_reaped = true;
    while (read_some(0)) {
    }
    m_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }

  // The last line the process printed that starts with `prefix` ("" if none).
  std::string line_starting(const std::string& prefix) const {
    std::string found;
    std::istringstream all(output());
    for (std::string l; std::getline(all, l);) {
      if (l.rfind(prefix, 0) == 0) found = l;
    }
    return found;
  }

  // Sends `sig` (e.g. SIGTERM: a clean stop) to the child.
  void send_signal(int sig) const {
    if (m_pid > 0 && !m_reaped) kill(m_pid, sig);
  }

  // Everything the peer printed after its ready line (and before, other than it).
  std::string output() const {
    std::string all;
    for (const auto& l : m_lines) {
      all += l + "\n";
    }
    return all + m_buffer;
  }

 private:
  bool read_some(int timeout_ms) {
    pollfd pfd{m_out, POLLIN, 0};
    if (poll(&pfd, 1, timeout_ms) <= 0) {
      return false;
    }
    char buf[4096];
    ssize_t n = read(m_out, buf, sizeof buf);
    if (n <= 0) {
      m_eof = true;
      return false;
    }
    m_buffer.append(buf, static_cast<std::size_t>(n));
    return true;
  }

  pid_t m_pid = -1;
  int m_out = -1;
  bool m_reaped = false;
  int m_status = -1;
  bool m_eof = false;
  std::string m_buffer;
  std::vector<std::string> m_lines;
};

// Gives this test process (and the peers it starts) a DDS domain of its own,
// so tests run in parallel by ctest never see each other's samples.
inline void use_private_domain() {
  if (std::getenv("PILCFD_DDS_DOMAIN") == nullptr) {
    std::string d = std::to_string(1 + getpid() % 200);
    setenv("PILCFD_DDS_DOMAIN", d.c_str(), 1);
  }
}

// Runs `exe args` through /bin/sh (exec: a signal the test sends reaches the
// program itself) with stderr joined to stdout, so a test reads its messages.
inline PeerProcess with_messages(const std::string& exe, const std::vector<std::string>& args) {
  std::string cmd = "exec " + exe;
  for (const auto& a : args) cmd += " '" + a + "'";
  return PeerProcess("/bin/sh", {"-c", cmd + " 2>&1"});
}

}  // namespace pilcfd::test
