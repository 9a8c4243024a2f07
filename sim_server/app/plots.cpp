#include "plots.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <system_error>

extern char** environ;

namespace pilcfd::sim_app {

namespace {

constexpr const char* k_python = "/usr/bin/python3";

// Runs `argv` (no shell) and returns its exit status, or -1 if it could not
// be started or did not exit normally. `quiet`: its output goes to /dev/null.
int run_program(const std::vector<std::string>& argv, bool quiet) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  }
  pid_t pid = 0;
  const int err = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::filesystem::path plot_script_path() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return exe.parent_path().parent_path() / "share" / "pilcfd" / "plot_runs.py";
}

PlotOutcome render_plots(const std::filesystem::path& out_dir, const std::vector<std::filesystem::path>& runs) {
  const std::filesystem::path script = plot_script_path();
  if (!std::filesystem::exists(script)) {
    return {PlotOutcome::skipped, "no plotting script at " + script.string()};
  }
  if (run_program({k_python, "-c", "import matplotlib, numpy"}, true) != 0) {
    return {PlotOutcome::skipped, std::string(k_python) + " cannot import matplotlib and numpy"};
  }
  std::vector<std::string> argv = {k_python, script.string(), "--out", out_dir.string()};
  for (const auto& r : runs) argv.push_back(r.string());
  const int rc = run_program(argv, false);
  if (rc != 0) {
    return {PlotOutcome::failed, script.string() + " exited with " + std::to_string(rc)};
  }
  return {};
}

}  // namespace pilcfd::sim_app
