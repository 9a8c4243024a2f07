#pragma once
// The launcher's functional tests start `pilcfd run` as a child of their
// own (its stdout and stderr on one pipe, its process id known: the signals
// go by PID to processes the test started) and look at the run folder.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"

namespace pilcfd::test {

inline const std::filesystem::path k_source = PILCFD_SOURCE_DIR;

// `pilcfd ARGS...` with its stderr on its stdout: /bin/sh execs the
// launcher, so the child's process id is the launcher's.
inline std::unique_ptr<PeerProcess> start_launcher(const std::vector<std::string>& args) {
  std::vector<std::string> sh = {"-c", "exec \"$0\" \"$@\" 2>&1", PILCFD_LAUNCHER};
  sh.insert(sh.end(), args.begin(), args.end());
  return std::make_unique<PeerProcess>("/bin/sh", sh);
}

// Reads the child's output until it holds `text` or `timeout` passes.
inline bool wait_for_text(PeerProcess& p, const std::string& text, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (p.output().find(text) != std::string::npos) return true;
    if (p.exited()) return p.output().find(text) != std::string::npos;
    p.wait_for_line("\x01 never printed", std::chrono::milliseconds(100));
  }
  return p.output().find(text) != std::string::npos;
}

// The children of `parent` whose command name (/proc/PID/comm) is `comm`.
inline std::vector<pid_t> children_named(pid_t parent, const std::string& comm) {
  std::vector<pid_t> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const auto close = line.rfind(')');
    const auto open = line.find('(');
    if (close == std::string::npos || open == std::string::npos) continue;
    char state = 0;
    long ppid = 0;
    if (std::sscanf(line.c_str() + close + 1, " %c %ld", &state, &ppid) != 2) continue;
    if (ppid == parent && line.substr(open + 1, close - open - 1) == comm) out.push_back(std::stoi(name));
  }
  return out;
}

inline bool process_alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && line.size() > close + 2 && line[close + 2] != 'Z';
}

inline nlohmann::json read_summary(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return nlohmann::json();
  return nlohmann::json::parse(in, nullptr, false);
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::filesystem::path fresh_dir(const std::string& tag) {
  const auto d = std::filesystem::path(::testing::TempDir()) / ("pilcfd_launcher_" + std::to_string(getpid()) + "_" + tag);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A copy of scenarios/NAME in `dir` with its data_dir made absolute and
// `edit` applied to its text.
template <class Edit>
std::filesystem::path scenario_copy(const std::string& name, const std::filesystem::path& dir, Edit edit) {
  std::string text = read_text(k_source / "scenarios" / name);
  const std::string from = "../data/uh60a";
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), (k_source / "data/uh60a").string());
  edit(text);
  const auto file = dir / name;
  std::ofstream(file) << text;
  return file;
}

}  // namespace pilcfd::test
