// Unit: the link emulator's impairment model (deploy/lab/linkem/model/impairment.hpp)
// alone, with its own seeded generator: the words it takes and refuses, the
// delay's mean and spread for each distribution, independent and burst
// (Gilbert-Elliott) loss against their expected fractions within binomial
// tolerances, a cut drops everything, and frames keep their order.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "impairment.hpp"

using namespace pilcfd::lab;

namespace {

struct Moments {
  double mean = 0.0, sd = 0.0;
  std::size_t n = 0;
};

// Frames 1 s apart (no frame waits for the one ahead): the delays as set.
Moments delays(const LinkSettings& s, std::size_t frames) {
  LinkDirection d(7);
  d.set(s);
  std::vector<double> v;
  for (std::size_t i = 0; i < frames; ++i) {
    const double t = static_cast<double>(i);
    const auto at = d.admit(t);
    if (at) v.push_back(*at - t);
  }
  Moments m;
  m.n = v.size();
  for (double x : v) m.mean += x;
  m.mean /= static_cast<double>(v.size());
  for (double x : v) m.sd += (x - m.mean) * (x - m.mean);
  m.sd = std::sqrt(m.sd / static_cast<double>(v.size() - 1));
  return m;
}

double loss_fraction(const LinkSettings& s, std::size_t frames, double* mean_burst = nullptr) {
  LinkDirection d(11);
  d.set(s);
  std::size_t lost = 0, bursts = 0;
  bool in_burst = false;
  for (std::size_t i = 0; i < frames; ++i) {
    const bool l = !d.admit(static_cast<double>(i));
    lost += l;
    if (l && !in_burst) ++bursts;
    in_burst = l;
  }
  if (mean_burst) *mean_burst = bursts ? static_cast<double>(lost) / static_cast<double>(bursts) : 0.0;
  return static_cast<double>(lost) / static_cast<double>(frames);
}

}  // namespace

TEST(LinkSettings, TakesNetemsWordsAndRefusesOthersNamingTheWord) {
  const LinkSettings s = parse_settings({"delay", "20ms", "5ms", "distribution", "uniform", "loss", "2.5%"});
  EXPECT_DOUBLE_EQ(s.delay_s, 0.020);
  EXPECT_DOUBLE_EQ(s.jitter_s, 0.005);
  EXPECT_EQ(s.distribution, JitterDistribution::uniform);
  EXPECT_EQ(s.loss, LossModel::independent);
  EXPECT_DOUBLE_EQ(s.loss_p, 0.025);
  EXPECT_EQ(describe(s), "delay 20ms 5ms distribution uniform loss 2.5%");
  const LinkSettings g = parse_settings({"loss", "gemodel", "1%", "25%"});
  EXPECT_EQ(g.loss, LossModel::gilbert_elliott);
  EXPECT_DOUBLE_EQ(g.ge_p, 0.01);
  EXPECT_DOUBLE_EQ(g.ge_r, 0.25);
  EXPECT_DOUBLE_EQ(g.ge_loss_bad, 1.0);
  EXPECT_DOUBLE_EQ(g.ge_loss_good, 0.0);
  EXPECT_TRUE(parse_settings({"cut"}).cut);
  EXPECT_EQ(describe(parse_settings({"off"})), "off");
  EXPECT_EQ(describe(parse_settings({})), "off");
  EXPECT_DOUBLE_EQ(parse_settings({"delay", "500us"}).delay_s, 0.0005);
  auto refused = [](std::vector<std::string> w, const std::string& names) {
    try {
      parse_settings(w);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << names;
  };
  refused({"delay", "20"}, "'20'");          // no unit
  refused({"delay", "11s"}, "0 to 10 s");    // out of range
  refused({"loss", "5"}, "0% to 100%");      // no percent sign
  refused({"loss", "120%"}, "0% to 100%");
  refused({"loss", "gemodel", "1%", "0%"}, "above 0%");
  refused({"delay", "1ms", "1ms", "distribution", "pareto"}, "normal, uniform");
  refused({"rate", "1mbit"}, "'rate'");
  refused({"off", "cut"}, "off");
}

TEST(LinkDirection, NormalJitterGivesTheSetMeanAndSpread) {
  const std::size_t n = 20000;
  const Moments m = delays(parse_settings({"delay", "20ms", "5ms"}), n);
  EXPECT_EQ(m.n, n);
  // Mean within 4 standard errors; the sample deviation within 4 of its
  // own (sd / sqrt(2 n)). 20 ms is 4 sigma from 0: the floor at 0 is negligible.
  EXPECT_NEAR(m.mean, 0.020, 4.0 * 0.005 / std::sqrt(n));
  EXPECT_NEAR(m.sd, 0.005, 4.0 * 0.005 / std::sqrt(2.0 * n));
}

TEST(LinkDirection, UniformJitterHasTheSameStandardDeviationAndABoundedRange) {
  LinkDirection d(3);
  d.set(parse_settings({"delay", "20ms", "5ms", "distribution", "uniform"}));
  double lo = 1.0, hi = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double x = *d.admit(i) - i;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  const double half = std::sqrt(3.0) * 0.005;  // uniform on [D - sqrt(3) J, D + sqrt(3) J]
  EXPECT_GE(lo, 0.020 - half - 1e-12);
  EXPECT_LE(hi, 0.020 + half + 1e-12);
  EXPECT_LT(lo, 0.020 - 0.95 * half);
  EXPECT_GT(hi, 0.020 + 0.95 * half);
  const Moments m = delays(parse_settings({"delay", "20ms", "5ms", "distribution", "uniform"}), 20000);
  EXPECT_NEAR(m.sd, 0.005, 4.0 * 0.005 / std::sqrt(2.0 * 20000));
}

TEST(LinkDirection, IndependentLossIsWithinABinomialTolerance) {
  const std::size_t n = 100000;
  const double p = 0.05;
  const double got = loss_fraction(parse_settings({"loss", "5%"}), n);
  EXPECT_NEAR(got, p, 4.0 * std::sqrt(p * (1 - p) / n));
}

TEST(LinkDirection, GilbertElliottLossComesInBurstsOfTheExpectedLength) {
  // p = 1 %, r = 25 %: a bad state 1/26 of the time, its bursts 1 / r = 4
  // frames long on average; the same mean loss with independent loss would
  // give bursts of 1 / (1 - loss) ~ 1.04.
  const LinkSettings s = parse_settings({"loss", "gemodel", "1%", "25%"});
  const std::size_t n = 400000;
  double burst = 0.0;
  const double got = loss_fraction(s, n, &burst);
  EXPECT_NEAR(mean_loss(s), 0.01 / 0.26, 1e-12);
  // Correlated frames: a tolerance wider than the binomial one (the bursts,
  // ~3,800 of them, are the independent unit).
  EXPECT_NEAR(got, mean_loss(s), 0.1 * mean_loss(s));
  EXPECT_NEAR(burst, 4.0, 0.3);
}

TEST(LinkDirection, ACutDropsEveryFrameAndOffPassesEveryOne) {
  LinkDirection d(5);
  d.set(parse_settings({"delay", "1ms", "cut"}));
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(d.admit(i).has_value());
  d.set(parse_settings({"off"}));
  for (int i = 0; i < 1000; ++i) {
    ASSERT_TRUE(d.admit(1000 + i).has_value());
    EXPECT_DOUBLE_EQ(*d.admit(2000 + i), 2000 + i);
  }
}

TEST(LinkDirection, FramesKeepTheirOrder) {
  LinkDirection d(9);
  d.set(parse_settings({"delay", "20ms", "10ms"}));
  double last = -1.0;
  for (int i = 0; i < 10000; ++i) {  // 1 ms apart: much closer than the jitter
    const double at = *d.admit(1e-3 * i);
    EXPECT_GE(at, last);
    last = at;
  }
}
