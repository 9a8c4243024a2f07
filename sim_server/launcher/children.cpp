#include "children.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "pilcfd/common/progress.hpp"

extern char** environ;

namespace pilcfd::launcher {

std::string relay_line(const std::string& prefix, const std::string& line, bool terminal, bool& bar_open) {
  if (const auto s = progress::parse_line(line)) {
    if (!terminal) return prefix + progress::format_human(*s) + "\n";
    std::string text = "\r" + prefix + progress::format_bar(*s);
    text += "\033[K";
    bar_open = !s->done;
    if (s->done) text += "\n";
    return text;
  }
  bar_open = false;
  return (terminal ? "\r\033[K" : "") + prefix + line + "\n";
}

Child::Child(std::string name, std::vector<std::string> argv, const std::filesystem::path& log_file,
             std::optional<std::string> echo_prefix, const std::vector<std::string>& env_extra, bool hold_stdin)
    : m_name(std::move(name)), m_log(log_file), m_echo(std::move(echo_prefix)), m_terminal(progress::is_terminal(STDOUT_FILENO)) {
  if (!m_log) throw std::runtime_error(log_file.string() + ": cannot write the log");
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  int in_fds[2] = {-1, -1};
  if (hold_stdin && pipe2(in_fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  std::vector<std::string> env_store;
  for (char** e = environ; *e != nullptr; ++e) env_store.emplace_back(*e);
  for (const auto& e : env_extra) env_store.push_back(e);
  std::vector<char*> env;
  for (auto& e : env_store) env.push_back(e.data());
  env.push_back(nullptr);
  const pid_t parent = getpid();
  m_pid = fork();
  if (m_pid < 0) throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  if (m_pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the launcher died before prctl
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    if (in_fds[0] >= 0) dup2(in_fds[0], STDIN_FILENO);
    execvpe(args[0], args.data(), env.data());
    const std::string msg = std::string("pilcfd: cannot start ") + args[0] + ": " + std::strerror(errno) + "\n";
    (void)!write(STDERR_FILENO, msg.data(), msg.size());
    _exit(127);
  }
  setpgid(m_pid, m_pid);  // also here: no race with signal_group
  close(fds[1]);
  m_fd = fds[0];
  if (in_fds[0] >= 0) close(in_fds[0]);
  m_stdin_fd = in_fds[1];
  m_hold_stdin = hold_stdin;
  m_started = std::chrono::steady_clock::now();
  m_log << "# " << m_name << " (pid " << m_pid << "):";
  for (const auto& a : argv) m_log << " " << a;
  m_log << "\n";
  m_log.flush();
}

Child::~Child() {
  end_bar();
  if (!m_ended && m_pid > 0) {
    signal_group(SIGKILL);
    int st = 0;
    waitpid(m_pid, &st, 0);
  }
  if (m_fd >= 0) close(m_fd);
  if (m_stdin_fd >= 0) close(m_stdin_fd);
}

void Child::line(const std::string& l) {
  m_log << l << "\n";
  if (m_echo) std::cout << relay_line(*m_echo, l, m_terminal, m_bar_open) << std::flush;
}

// A bar the child left unended (it died before its final line).
void Child::end_bar() {
  if (m_bar_open) std::cout << "\n" << std::flush;
  m_bar_open = false;
}

bool Child::pump() {
  if (m_fd < 0) return false;
  char buf[8192];
  const ssize_t n = read(m_fd, buf, sizeof buf);
  if (n <= 0) {
    if (!m_buf.empty()) line(m_buf);
    m_buf.clear();
    close(m_fd);
    m_fd = -1;
    m_log.flush();
    return false;
  }
  m_buf.append(buf, static_cast<std::size_t>(n));
  for (auto pos = m_buf.find('\n'); pos != std::string::npos; pos = m_buf.find('\n')) {
    line(m_buf.substr(0, pos));
    m_buf.erase(0, pos + 1);
  }
  m_log.flush();
  return true;
}

bool Child::reap() {
  if (m_ended) return true;
  int st = 0;
  rusage ru{};
  if (wait4(m_pid, &st, WNOHANG, &ru) != m_pid) return false;
  m_ended = true;
  if (m_stdin_fd >= 0) close(m_stdin_fd);
  m_stdin_fd = -1;
  m_status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  m_cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  while (pump()) {
  }
  end_bar();
  return true;
}

std::string Child::status_text() const {
  if (!m_ended) return "running";
  if (m_status > 128) return "killed by signal " + std::to_string(m_status - 128);
  return "exit status " + std::to_string(m_status);
}

void Child::signal_group(int sig) {
  if (m_pid <= 0 || m_ended) return;
  // An agent that passes no signal (ssh, hold_stdin): a stop is its stdin
  // closed, which stops the remote command (hosts.hpp); the agent ends
  // when the command has. Only SIGKILL goes to the agent itself.
  if (m_hold_stdin && sig != SIGKILL) {
    if ((sig == SIGTERM || sig == SIGINT || sig == SIGHUP) && m_stdin_fd >= 0) {
      close(m_stdin_fd);
      m_stdin_fd = -1;
    }
    return;
  }
  kill(-m_pid, sig);
}

void Child::signal_group_left(int sig) const {
  if (m_pid > 0) kill(-m_pid, sig);
}

namespace {

// The members of process group `pgrp` in the state `keep` accepts, from /proc.
template <class Keep>
std::vector<pid_t> group_members(pid_t pgrp, Keep keep) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat;
    if (!std::getline(in, stat)) continue;
    // "pid (comm) state ppid pgrp ...": comm may hold spaces and parentheses.
    const auto close_paren = stat.rfind(')');
    if (close_paren == std::string::npos) continue;
    char state = 0;
    long ppid = 0, group = 0;
    if (std::sscanf(stat.c_str() + close_paren + 1, " %c %ld %ld", &state, &ppid, &group) != 3) continue;
    if (group == pgrp && keep(state)) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

}  // namespace

std::vector<pid_t> Child::stopped_members() const {
  if (m_ended || m_pid <= 0) return {};
  return group_members(m_pid, [](char state) { return state == 'T' || state == 't'; });
}

// A zombie is no member left: it runs nothing (its reaper may be slow).
bool Child::group_left() const {
  return m_pid > 0 && !group_members(m_pid, [](char state) { return state != 'Z' && state != 'X'; }).empty();
}

void pump_all(std::vector<Child*> children, std::chrono::milliseconds timeout) {
  std::vector<pollfd> fds;
  std::vector<Child*> who;
  for (Child* c : children) {
    if (c != nullptr && c->output_fd() >= 0) {
      fds.push_back(pollfd{c->output_fd(), POLLIN, 0});
      who.push_back(c);
    }
  }
  if (fds.empty()) {
    poll(nullptr, 0, static_cast<int>(timeout.count()));
  } else if (poll(fds.data(), fds.size(), static_cast<int>(timeout.count())) > 0) {
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].revents != 0) who[i]->pump();
    }
  }
  for (Child* c : children) {
    if (c != nullptr) c->reap();
  }
}

}  // namespace pilcfd::launcher
