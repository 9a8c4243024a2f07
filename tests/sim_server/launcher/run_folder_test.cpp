// `pilcfd run`'s run folder cannot lie (docs/launcher.md, "The run
// folder"): a folder holding an earlier run is refused unless --overwrite,
// which clears it; summary.json is written last, from this run only, and
// on a full disk not at all (a message on stderr instead); the numeric
// options are finite and in range, and a refused command line exits 2.
// Uncoupled lockstep runs of hover_hold (a few seconds each).
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>

#include "launch.hpp"

using namespace pilcfd::test;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

class LauncherRunFolder : public ::testing::Test {
 protected:
  void SetUp() override { use_private_domain(); }
};

const std::string k_hover_hold = (k_source / "scenarios/hover_hold.toml").string();

}  // namespace

TEST_F(LauncherRunFolder, AFolderHoldingAnEarlierRunIsRefusedUnlessOverwriteWhichClearsIt) {
  const fs::path dir = fresh_dir("earlier");
  const fs::path run = dir / "run";
  fs::create_directories(run);
  std::ofstream(run / "summary.json") << "{\"passed\": true, \"from\": \"an earlier run\"}\n";
  std::ofstream(run / "timeseries.csv") << "t_s\n0\n";
  auto refused = start_launcher({"run", k_hover_hold, "--out", run.string(), "--no-plots"});
  EXPECT_EQ(refused->wait_exit(60s), 2) << refused->output();
  EXPECT_NE(refused->output().find(run.string() + ": the run folder holds an earlier run"), std::string::npos)
      << refused->output();
  EXPECT_NE(refused->output().find("--overwrite"), std::string::npos) << refused->output();
  EXPECT_NE(read_text(run / "summary.json").find("an earlier run"), std::string::npos);  // untouched

  auto cleared = start_launcher({"run", k_hover_hold, "--out", run.string(), "--no-plots", "--overwrite"});
  ASSERT_EQ(cleared->wait_exit(120s), 0) << cleared->output();
  const nlohmann::json s = read_summary(run);
  EXPECT_TRUE(s["passed"].get<bool>()) << s.dump(2);
  EXPECT_FALSE(s.contains("from"));  // nothing of the earlier run
  EXPECT_EQ(s["scenario"]["name"], "hover_hold");
  EXPECT_GT(read_text(run / "timeseries.csv").size(), 1000u);
  EXPECT_FALSE(fs::exists(run / "sim"));  // the sim's own folder, moved up
}

TEST_F(LauncherRunFolder, NumericOptionsAreFiniteAndInRangeAndARefusedCommandLineExits2) {
  const fs::path dir = fresh_dir("options");
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"--ranks", "nan"}, {"--ranks", "0"}, {"--ranks", "1e9"}, {"--ranks", "-3"}, {"--no-such-flag"},
           {"--pace", "scaled:nan"}}) {
    std::vector<std::string> args = {"run", k_hover_hold, "--out", (dir / "run").string(), "--no-plots"};
    args.insert(args.end(), bad.begin(), bad.end());
    auto p = start_launcher(args);
    EXPECT_EQ(p->wait_exit(60s), 2) << bad[0] << ": " << p->output();
    EXPECT_NE(p->output().find(bad[0].rfind("--no", 0) == 0 ? bad[0] : bad[0].substr(0, 6)), std::string::npos)
        << p->output();
    EXPECT_FALSE(fs::exists(dir / "run")) << bad[0];
  }
}

// A full disk: the run folder on a tmpfs with no room left. Whatever the
// sim managed, the launcher's summary.json cannot be written: no file
// under that name (not a 0-byte one), and stderr says so.
TEST_F(LauncherRunFolder, OnAFullDiskNoSummaryIsLeftUnderItsNameAndStderrSaysSo) {
  const fs::path dir = fresh_dir("full");
  const fs::path mnt = dir / "tmpfs";
  fs::create_directories(mnt);
  if (mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64k") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << "): the full-disk case needs one";
  }
  struct Unmount {
    fs::path at;
    ~Unmount() { umount2(at.c_str(), MNT_DETACH); }
  } unmount{mnt};
  {  // fill it
    std::ofstream fill(mnt / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    for (int i = 0; i < 64 && fill; ++i) fill << block << std::flush;
  }
  const fs::path run = mnt / "run";
  auto p = start_launcher({"run", k_hover_hold, "--out", run.string(), "--no-plots"});
  const int status = p->wait_exit(120s);
  EXPECT_NE(status, 0) << p->output();
  EXPECT_NE(status, -1) << p->output();
  EXPECT_FALSE(fs::exists(run / "summary.json")) << p->output();
  EXPECT_FALSE(fs::exists(run / "summary.json.tmp")) << p->output();
  EXPECT_NE(p->output().find("has no summary.json"), std::string::npos) << p->output();
}
