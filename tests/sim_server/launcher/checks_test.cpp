// `pilcfd run` checks the whole scenario before it starts anything
// (docs/launcher.md, "Checks"): the run's choices as pilcfd-sim checks them
// (scenario::apply_run_choices) and the CFD half of a coupled scenario. A
// refused scenario ends with status 2 and a message naming the file and the
// key, and leaves no run folder.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include "text_files.hpp"

namespace fs = std::filesystem;

using pilcfd::test::read_text;
using pilcfd::test::replace_once;

namespace {

const fs::path k_source = PILCFD_SOURCE_DIR;

struct Refusal {
  int status = -1;
  std::string output;  // stdout and stderr
};

Refusal launch(const fs::path& scenario, const fs::path& out) {
  const std::string cmd = std::string(PILCFD_LAUNCHER) + " run " + scenario.string() + " --out " + out.string() +
                          " --no-plots 2>&1";
  Refusal r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) r.output.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

fs::path work_dir(const std::string& tag) {
  const fs::path d = fs::path(::testing::TempDir()) / ("pilcfd_launcher_checks_" + std::to_string(getpid()) + "_" + tag);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(LauncherChecks, APilotedScenarioAtLockstepPaceIsRefusedBeforeAnythingStarts) {
  const fs::path dir = work_dir("piloted");
  const Refusal r = launch(k_source / "scenarios/piloted_hover.toml", dir / "run");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("piloted_hover.toml: controller.mode = \"piloted\" needs --pace realtime or scaled:F"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "run"));
}

TEST(LauncherChecks, ACoupledScenarioWhoseCfdHalfIsBadIsRefusedBeforeAnythingStarts) {
  const fs::path dir = work_dir("cfd_half");
  std::string text = read_text(k_source / "scenarios/hover_ige_1R_smoke.toml");
  replace_once(text, "data_dir = \"../data/uh60a\"", "data_dir = \"" + (k_source / "data/uh60a").string() + "\"");
  replace_once(text, "[cfd.numerics]\n", "[cfd.numerics]\nnot_a_key = 1\n");
  const fs::path scenario = dir / "bad_cfd_half.toml";
  std::ofstream(scenario) << text;
  const Refusal r = launch(scenario, dir / "run");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bad_cfd_half.toml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cfd.numerics.not_a_key"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "run"));
}
