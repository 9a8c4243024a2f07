// The shared runtime helpers of common/: files written into place, CPU
// seconds and stop signals, nearest-rank percentiles, command lines, run
// folders.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <ctime>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pilcfd/common/cli.hpp"
#include "pilcfd/common/files.hpp"
#include "pilcfd/common/percentile.hpp"
#include "pilcfd/common/process.hpp"
#include "pilcfd/common/run_folder.hpp"
#include "text_files.hpp"

namespace fs = std::filesystem;

using pilcfd::test::read_text;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::path(::testing::TempDir()) / ("pilcfd_common_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(AtomicFiles, TextReplacesTheOldFileWholeAndLeavesNoTemporary) {
  const fs::path d = fresh_dir("text");
  const fs::path f = d / "summary.json";
  pilcfd::files::write_text_atomically(f, "old\n");
  pilcfd::files::write_text_atomically(f, "{\"new\": 1}\n");
  EXPECT_EQ(read_text(f), "{\"new\": 1}\n");
  EXPECT_FALSE(fs::exists(pilcfd::files::temporary_for(f)));
  EXPECT_EQ(pilcfd::files::temporary_for(f), d / "summary.json.tmp");
}

TEST(AtomicFiles, BinaryPiecesAreWrittenInOrder) {
  const fs::path f = fresh_dir("bytes") / "a.bin";
  const char head[3] = {'P', 'C', 'K'};
  const double values[2] = {1.5, -2.25};
  pilcfd::files::write_bytes_atomically(f, {{head, sizeof head}, {values, sizeof values}});
  const std::string got = read_text(f);
  ASSERT_EQ(got.size(), sizeof head + sizeof values);
  EXPECT_EQ(got.substr(0, 3), "PCK");
  double back[2];
  std::memcpy(back, got.data() + 3, sizeof back);
  EXPECT_EQ(back[0], 1.5);
  EXPECT_EQ(back[1], -2.25);
}

TEST(AtomicFiles, AWriterThatThrowsKeepsTheOldFileAndLeavesNoTemporary) {
  const fs::path f = fresh_dir("throw") / "out.csv";
  pilcfd::files::write_text_atomically(f, "complete\n");
  EXPECT_THROW(pilcfd::files::write_atomically(f,
                                               [](std::ostream& o) {
                                                 o << "half";
                                                 throw std::runtime_error("disk gone");
                                               }),
               std::runtime_error);
  EXPECT_EQ(read_text(f), "complete\n");
  EXPECT_FALSE(fs::exists(pilcfd::files::temporary_for(f)));
}

TEST(AtomicFiles, AnUnwritableFolderIsAnErrorNamingTheFile) {
  if (geteuid() == 0) {
    // Root writes into a read-only folder: use a folder that does not exist instead.
    const fs::path f = fresh_dir("ro") / "missing" / "x.json";
    try {
      pilcfd::files::write_text_atomically(f, "x");
      FAIL() << "a write into a missing folder must fail";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(f));
    return;
  }
  const fs::path d = fresh_dir("ro");
  fs::permissions(d, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(pilcfd::files::write_text_atomically(d / "x.json", "x"), std::runtime_error);
  fs::permissions(d, fs::perms::owner_all);
}

TEST(AtomicFiles, CommitFailureRemovesTheTemporaryAndNamesBoth) {
  const fs::path d = fresh_dir("commit");
  const fs::path tmp = d / "x.tmp";
  std::ofstream(tmp) << "x";
  const fs::path into = d / "no_such_folder" / "x";
  try {
    pilcfd::files::commit(tmp, into);
    FAIL() << "renaming into a missing folder must fail";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(into.string()), std::string::npos) << what;
    EXPECT_NE(what.find(tmp.string()), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(tmp));
}

TEST(ProcessCpu, BusyWorkIsCountedAndSleepIsNot) {
  // Spin until the kernel's own process CPU clock (CLOCK_PROCESS_CPUTIME_ID,
  // an independent reading) has advanced 0.2 s, however loaded the machine
  // is; getrusage must see the same work to within its tick.
  auto process_clock_s = [] {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  const double before = pilcfd::process::cpu_seconds();
  const double clock_before = process_clock_s();
  volatile double x = 0.0;
  while (process_clock_s() - clock_before < 0.2) x = x + 1.0;
  const double busy = pilcfd::process::cpu_seconds() - before;
  const double by_clock = process_clock_s() - clock_before;
  // getrusage counts in scheduler ticks (4 ms at most with HZ 250): within 0.02 s.
  EXPECT_NEAR(busy, by_clock, 0.02);
  const double before_sleep = pilcfd::process::cpu_seconds();
  usleep(300'000);
  EXPECT_LT(pilcfd::process::cpu_seconds() - before_sleep, 0.02) << "a sleeping process uses no CPU";
  const auto t = pilcfd::process::cpu_times();
  EXPECT_NEAR(t.total_s(), t.user_s + t.system_s, 0.0);
  EXPECT_GT(pilcfd::process::peak_rss_mb(), 1.0) << "a running test process holds more than 1 MB";
  EXPECT_LT(pilcfd::process::peak_rss_mb(), 1024.0);
}

TEST(StopSignals, ASignalSetsTheFlagWithItsNumberInsteadOfEndingTheProcess) {
  pilcfd::process::clear_stop_signal();
  pilcfd::process::install_stop_signals();
  EXPECT_FALSE(pilcfd::process::stop_requested());
  ASSERT_EQ(::raise(SIGTERM), 0);
  EXPECT_EQ(pilcfd::process::stop_signal(), SIGTERM);
  ASSERT_EQ(::raise(SIGINT), 0);
  EXPECT_EQ(pilcfd::process::stop_signal(), SIGINT) << "the last signal is kept";
  pilcfd::process::clear_stop_signal();
  EXPECT_FALSE(pilcfd::process::stop_requested());
  ASSERT_EQ(::raise(SIGTERM), 0);
  EXPECT_EQ(pilcfd::process::take_stop_signal(), SIGTERM) << "taken: read and cleared at once";
  EXPECT_EQ(pilcfd::process::take_stop_signal(), 0);
  EXPECT_FALSE(pilcfd::process::stop_requested());
  EXPECT_EQ(pilcfd::process::signal_name(SIGINT), "SIGINT");
  EXPECT_EQ(pilcfd::process::signal_name(SIGTERM), "SIGTERM");
  EXPECT_EQ(pilcfd::process::signal_name(SIGKILL), "SIGKILL");
  EXPECT_EQ(pilcfd::process::signal_name(SIGUSR1), "signal " + std::to_string(SIGUSR1));
  pilcfd::process::install_stop_signals({SIGUSR1});
  ASSERT_EQ(::raise(SIGUSR1), 0);
  EXPECT_EQ(pilcfd::process::stop_signal(), SIGUSR1);
  pilcfd::process::clear_stop_signal();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGUSR1, SIG_DFL);
}

TEST(Percentile, NearestRankByItsDefinition) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);  // 100 .. 1, unsorted order
  EXPECT_EQ(pilcfd::stats::percentile(v, 0.50), 50.0);
  EXPECT_EQ(pilcfd::stats::percentile(v, 0.99), 99.0);
  EXPECT_EQ(pilcfd::stats::percentile(v, 1.00), 100.0);
  EXPECT_EQ(pilcfd::stats::percentile(v, 0.001), 1.0) << "rank at least 1";
  EXPECT_EQ(pilcfd::stats::percentile(v, 0.0), 1.0);
  EXPECT_EQ(pilcfd::stats::percentile({}, 0.5), 0.0);
  EXPECT_EQ(pilcfd::stats::percentile({}, 0.5, -1.0), -1.0);
  std::vector<double> none;
  EXPECT_FALSE(pilcfd::stats::percentile_in_place(none, 0.5).has_value());
  // Three values: p50 is rank ceil(1.5) = 2.
  EXPECT_EQ(pilcfd::stats::percentile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_EQ(pilcfd::stats::nearest_rank_index(3, 0.5), 1u);
  EXPECT_EQ(pilcfd::stats::nearest_rank_index(1, 0.99), 0u);
}

// ---- command lines -----------------------------------------------------

namespace {

// Parses `args` into an app with one bounded number; the exit code of a refusal.
int parse_number(std::vector<std::string> args, double* value = nullptr) {
  CLI::App app{"test"};
  double v = 1.0;
  app.add_option("--speed-kt", v, "speed")->check(pilcfd::cli::finite_range(-50.0, 200.0));
  std::vector<const char*> argv{"test"};
  for (const auto& a : args) argv.push_back(a.c_str());
  int rc = -1;
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const bool ok = pilcfd::cli::parse(app, static_cast<int>(argv.size()), argv.data(), rc);
  testing::internal::GetCapturedStdout();
  testing::internal::GetCapturedStderr();
  if (value != nullptr) *value = v;
  return ok ? -1 : rc;
}

}  // namespace

TEST(CommandLine, FiniteNumbersInRangeAreTakenEverythingElseExitsTwo) {
  double v = 0.0;
  EXPECT_EQ(parse_number({"--speed-kt", "80"}, &v), -1);
  EXPECT_EQ(v, 80.0);
  EXPECT_EQ(parse_number({"--speed-kt", "-50"}, &v), -1) << "the bounds are inside the range";
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "1e400", "200.0001", "-51", "80kt", "", "0x"}) {
    EXPECT_EQ(parse_number({"--speed-kt", bad}), pilcfd::cli::k_bad_input) << bad;
  }
  EXPECT_EQ(parse_number({"--no-such-flag"}), pilcfd::cli::k_bad_input) << "an unknown flag is bad input too";
  EXPECT_EQ(parse_number({"--help"}), 0);
}

TEST(CommandLine, TheRefusalNamesTheValueAndTheRange) {
  std::string s = "nan";
  EXPECT_NE(pilcfd::cli::finite_range(0.0, 1.0)(s).find("not a finite number"), std::string::npos);
  s = "3";
  EXPECT_NE(pilcfd::cli::finite_range(0.0, 1.0)(s).find("outside [0, 1]"), std::string::npos);
  s = "0.5";
  EXPECT_EQ(pilcfd::cli::finite_range(0.0, 1.0)(s), "");
}

// ---- run folders ---------------------------------------------------------

TEST(RunFolder, ANewOrEmptyFolderIsTakenAndAnEarlierRunIsRefusedUnlessOverwritten) {
  const fs::path d = fresh_dir("run_folder");
  const fs::path run = d / "runs" / "hover";
  pilcfd::files::prepare_run_folder(run, false);
  EXPECT_TRUE(fs::is_directory(run));
  pilcfd::files::prepare_run_folder(run, false);  // empty: fine
  std::ofstream(run / "summary.json") << "{\"passed\": true}";
  fs::create_directories(run / "cfd" / "slices");
  std::ofstream(run / "cfd" / "slices" / "s.txt") << "x";
  try {
    pilcfd::files::prepare_run_folder(run, false);
    FAIL() << "a folder with an earlier run must be refused";
  } catch (const pilcfd::files::RunFolderError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(run.string()), std::string::npos) << what;
    EXPECT_NE(what.find("--overwrite"), std::string::npos) << what;
  }
  EXPECT_TRUE(fs::exists(run / "summary.json")) << "a refusal touches nothing";
  pilcfd::files::prepare_run_folder(run, true);
  EXPECT_TRUE(fs::is_directory(run));
  EXPECT_TRUE(fs::is_empty(run)) << "--overwrite clears the earlier run";
  const fs::path file = d / "not_a_folder";
  std::ofstream(file) << "x";
  EXPECT_THROW(pilcfd::files::prepare_run_folder(file, true), pilcfd::files::RunFolderError);
  EXPECT_TRUE(fs::exists(file)) << "a file in the way is never removed";
}

TEST(RunFolder, TheCheckRefusesWhatPreparingWouldAndChangesNothing) {
  const fs::path d = fresh_dir("run_folder_check");
  const fs::path run = d / "new";
  pilcfd::files::check_run_folder(run, false);
  EXPECT_FALSE(fs::exists(run)) << "the check makes nothing";
  fs::create_directories(run);
  pilcfd::files::check_run_folder(run, false);  // empty: fine
  std::ofstream(run / "summary.json") << "{}";
  EXPECT_THROW(pilcfd::files::check_run_folder(run, false), pilcfd::files::RunFolderError);
  pilcfd::files::check_run_folder(run, true);
  EXPECT_TRUE(fs::exists(run / "summary.json")) << "the check clears nothing, even with overwrite";
  const fs::path file = d / "a_file";
  std::ofstream(file) << "x";
  EXPECT_THROW(pilcfd::files::check_run_folder(file, true), pilcfd::files::RunFolderError);
}
