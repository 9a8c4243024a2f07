// Functional, needs root (network namespaces; skipped with a message where
// `ip netns` is not permitted): the link emulator carrying the sim host's
// link in a lab of its own (PILCFD_LAB_EMULATED="sim"), measured with a UDP
// echo between the sim and cockpit hosts, the settings changed at run time
// with `netns.sh netem / cut / restore`: the round trip's mean and spread as
// set (the delay is added each way), the loss fraction within a binomial
// tolerance, a cut drops everything and a restore passes everything again.
// On a host with a veth link, netem uses tc, and says what to do on a
// kernel without sch_netem.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

namespace {

const std::string k_netns = std::string(PILCFD_SOURCE_DIR) + "/deploy/lab/netns.sh";
const std::string k_lab = "i19lk" + std::to_string(getpid());
const std::string k_env = "PILCFD_LAB=" + k_lab + " PILCFD_LAB_EMULATED=sim PILCFD_LINKEM=" + PILCFD_LINKEM_EXE + " ";

struct Ran {
  int status = -1;
  std::string out;
};

// `cmd` through the shell, its stdout and stderr.
Ran sh(const std::string& cmd) {
  Ran r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p) != nullptr) r.out += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

Ran lab(const std::string& args) { return sh(k_env + k_netns + " " + args); }

nlohmann::json probe(int count, int timeout_ms) {
  const Ran r = lab("exec sim " + std::string(PILCFD_LAB_ECHO_EXE) + " probe 10.210.0.2 7007 " + std::to_string(count) +
                    " " + std::to_string(timeout_ms));
  EXPECT_EQ(r.status, 0) << r.out;
  try {
    return nlohmann::json::parse(r.out);
  } catch (const std::exception&) {
    ADD_FAILURE() << "not a probe's JSON: " << r.out;
    return {{"sent", count}, {"received", 0}, {"rtt_mean_ms", 0.0}, {"rtt_std_ms", 0.0}};
  }
}

class LabLink : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Ran can = sh("ip netns add " + k_lab + "-probe && ip netns del " + k_lab + "-probe");
    if (can.status != 0) {
      s_skip = "network namespaces are not permitted here (ip netns add: " + can.out + ")";
      return;
    }
    lab("down");
    const Ran up = lab("up");
    ASSERT_EQ(up.status, 0) << up.out;
    s_echo = fork();
    if (s_echo == 0) {
      const std::string env_lab = "PILCFD_LAB=" + k_lab;
      putenv(const_cast<char*>(env_lab.c_str()));
      execl(k_netns.c_str(), k_netns.c_str(), "exec", "cockpit", PILCFD_LAB_ECHO_EXE, "serve", "7007",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    // Until the echo server answers (starting it in its namespace takes a
    // while on a loaded machine).
    for (int i = 0; i < 20 && probe(1, 500)["received"].get<int>() == 0; ++i) {
    }
    ASSERT_EQ(probe(1, 1000)["received"].get<int>(), 1) << "the echo server in the cockpit host never answered";
  }
  static void TearDownTestSuite() {
    if (s_echo > 0) {
      kill(s_echo, SIGTERM);
      waitpid(s_echo, nullptr, 0);
    }
    if (s_skip.empty()) lab("down");
    // Nothing of this lab is left.
    EXPECT_EQ(sh("ip netns list | grep -c " + k_lab).out, "0\n");
  }
  void SetUp() override {
    if (!s_skip.empty()) GTEST_SKIP() << s_skip;
  }
  static inline std::string s_skip;
  static inline pid_t s_echo = -1;
};

}  // namespace

TEST_F(LabLink, TheEmulatedLinkAddsTheSetDelayAndSpreadEachWay) {
  ASSERT_EQ(lab("emulated").out, "sim\n");
  const nlohmann::json base = probe(50, 1000);
  ASSERT_EQ(base["received"].get<int>(), 50) << base.dump();
  const double base_ms = base["rtt_mean_ms"].get<double>();
  EXPECT_LT(base_ms, 10.0);
  ASSERT_EQ(lab("netem sim delay 20ms 5ms").status, 0);
  const nlohmann::json d = probe(150, 1000);
  lab("netem sim off");
  EXPECT_EQ(d["received"].get<int>(), 150);
  // Two crossings of the sim's link: 2 x 20 ms, and sqrt(2) x 5 ms of
  // spread (independent normals). Mean within 4 standard errors and 1.5 ms
  // of scheduling on a loaded machine; the spread within 25 %.
  const double sd = std::sqrt(2.0) * 5.0;
  EXPECT_NEAR(d["rtt_mean_ms"].get<double>(), 40.0 + base_ms, 4.0 * sd / std::sqrt(150.0) + 1.5) << d.dump();
  EXPECT_NEAR(d["rtt_std_ms"].get<double>(), sd, 0.25 * sd) << d.dump();
}

TEST_F(LabLink, LossOnTheEmulatedLinkIsWithinABinomialTolerance) {
  ASSERT_EQ(lab("netem sim loss 10%").status, 0);
  const int n = 400;
  const nlohmann::json l = probe(n, 60);
  lab("netem sim off");
  // A probe comes back if both crossings pass: 0.9^2.
  const double p = 0.81;
  const double got = l["received"].get<double>() / n;
  EXPECT_NEAR(got, p, 4.0 * std::sqrt(p * (1.0 - p) / n)) << l.dump();
}

TEST_F(LabLink, ACutDropsEverythingAndARestorePassesAgain) {
  ASSERT_EQ(lab("cut sim").status, 0);
  EXPECT_EQ(probe(20, 100)["received"].get<int>(), 0);
  ASSERT_EQ(lab("restore sim").status, 0);
  EXPECT_EQ(probe(20, 1000)["received"].get<int>(), 20);
  // Refused settings are refused before anything changes (exit 2).
  const Ran bad = lab("netem sim delay 20");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("'20'"), std::string::npos) << bad.out;
}

TEST_F(LabLink, NetemOnAVethLinkUsesTcOrSaysHowToEmulateIt) {
  const Ran r = lab("netem cockpit delay 1ms");
  if (r.status == 0) {  // this kernel has sch_netem
    EXPECT_EQ(lab("netem cockpit off").status, 0);
    return;
  }
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("no sch_netem"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PILCFD_LAB_EMULATED"), std::string::npos) << r.out;
}
