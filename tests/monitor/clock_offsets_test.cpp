// The clock-offset estimate (monitor/include/pilcfd/monitor/clock_offsets.hpp)
// on synthetic probe exchanges with a known offset and asymmetric, random
// delays, and the pilot latency / round trip corrected by it in the metrics.
// Pure library: no DDS, no clock.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "pilcfd/monitor/clock_offsets.hpp"
#include "pilcfd/monitor/metrics.hpp"
#include "pilcfd/monitor/report.hpp"

using namespace pilcfd::monitor;

namespace {

constexpr std::int64_t k_us = 1'000;
constexpr std::int64_t k_ms = 1'000'000;
constexpr std::int64_t k_t0 = 5'000'000 * k_ms;  // an arbitrary CLOCK_MONOTONIC origin

// One exchange with the replier's clock `offset_ns` ahead of the monitor's:
// the probe takes `there_ns` on the wire, the replier `hold_ns` between
// taking it and writing the reply, the reply `back_ns`.
ClockReplyRecord exchange(std::uint32_t id, const char* host, const char* process, std::int64_t t1, std::int64_t offset_ns,
                          std::int64_t there_ns, std::int64_t hold_ns, std::int64_t back_ns) {
  // (Built whole: assigning a short literal to the string members trips
  // GCC 12's -Wrestrict false positive at -O3.)
  const std::int64_t t2 = t1 + there_ns + offset_ns;
  const std::int64_t t3 = t2 + hold_ns;
  return ClockReplyRecord{id, std::string(host), std::string(process), t1, t2, t3, t3 - offset_ns + back_ns};
}

}  // namespace

TEST(ClockOffsets, ConstantAsymmetricDelaysLeaveAnErrorWithinHalfTheDelay) {
  // 4 ms out, 0.5 ms back, every time: the symmetric assumption is wrong by
  // (4 - 0.5) / 2 = 1.75 ms, which the half-delay uncertainty (2.25 ms) covers.
  OffsetEstimator e;
  const std::int64_t offset = 1'234'567'890;
  for (int i = 0; i < 20; ++i) {
    auto r = exchange(1, "h", "p", k_t0 + i * 250 * k_ms, offset, 4 * k_ms, 30 * k_us, 500 * k_us);
    ASSERT_TRUE(e.add(r.t1_ns, r.t2_ns, r.t3_ns, r.t4_ns));
  }
  ASSERT_TRUE(e.estimate());
  EXPECT_NEAR(e.estimate()->offset_ms, 1234.567890 + 1.75, 1e-9);
  EXPECT_NEAR(e.estimate()->delay_ms, 4.5, 1e-9);
  EXPECT_NEAR(e.estimate()->spread_ms, 0.0, 1e-9);
  EXPECT_NEAR(e.estimate()->uncertainty_ms, 2.25, 1e-9);
  EXPECT_LE(std::abs(e.estimate()->offset_ms - 1234.56789), e.estimate()->uncertainty_ms);
}

TEST(ClockOffsets, RandomAsymmetricDelaysAreFilteredByTheMinimumDelay) {
  // Outbound 0.2..8 ms (a loaded replier takes the probe late), back
  // 0.1..2 ms, held 10..300 us: several offsets, positive and negative.
  std::mt19937 rng(19);
  std::uniform_int_distribution<std::int64_t> there(200 * k_us, 8 * k_ms), back(100 * k_us, 2 * k_ms),
      hold(10 * k_us, 300 * k_us);
  for (std::int64_t offset : {std::int64_t{0}, std::int64_t{-7'654'321}, std::int64_t{86'400} * 1'000'000'000,
                              std::int64_t{3'000'001}}) {
    OffsetEstimator e;
    for (int i = 0; i < 100; ++i) {
      auto r = exchange(1, "h", "p", k_t0 + i * 250 * k_ms, offset, there(rng), hold(rng), back(rng));
      ASSERT_TRUE(e.add(r.t1_ns, r.t2_ns, r.t3_ns, r.t4_ns));
      const auto& est = *e.estimate();
      const double error_ms = est.offset_ms - static_cast<double>(offset) * 1e-6;
      EXPECT_LE(std::abs(error_ms), est.uncertainty_ms) << "offset " << offset << " after " << i + 1 << " exchanges";
    }
    // With 32 exchanges in the window the best delay is small: a useful bound.
    EXPECT_EQ(e.estimate()->window, OffsetEstimator::k_window);
    EXPECT_LT(e.estimate()->uncertainty_ms, 4.0);
    EXPECT_GT(e.estimate()->uncertainty_ms, 0.15);  // half the least possible delay
  }
}

TEST(ClockOffsets, RefusesImpossibleStampsAndFollowsAStepWithinAWindow) {
  OffsetEstimator e;
  EXPECT_FALSE(e.add(k_t0, k_t0 + 5 * k_ms, k_t0 + 4 * k_ms, k_t0 + 1 * k_ms));  // t3 before t2
  EXPECT_FALSE(e.add(k_t0, k_t0 + 10 * k_ms, k_t0 + 11 * k_ms, k_t0 + 0));       // delay < 0
  EXPECT_EQ(e.refused(), 2u);
  EXPECT_FALSE(e.estimate());
  for (int i = 0; i < 40; ++i) {
    auto r = exchange(1, "h", "p", k_t0 + i * 250 * k_ms, 100 * k_ms, 1 * k_ms, 0, 1 * k_ms);
    e.add(r.t1_ns, r.t2_ns, r.t3_ns, r.t4_ns);
  }
  EXPECT_NEAR(e.estimate()->offset_ms, 100.0, 1e-9);
  // The replier's clock steps by +50 ms: the older, equally good exchanges
  // leave the window and the estimate follows.
  for (int i = 40; i < 40 + static_cast<int>(OffsetEstimator::k_window); ++i) {
    auto r = exchange(1, "h", "p", k_t0 + i * 250 * k_ms, 150 * k_ms, 1 * k_ms, 0, 1 * k_ms);
    e.add(r.t1_ns, r.t2_ns, r.t3_ns, r.t4_ns);
  }
  EXPECT_NEAR(e.estimate()->offset_ms, 150.0, 1e-9);
  EXPECT_NEAR(e.estimate()->uncertainty_ms, 1.0, 1e-9);
}

TEST(ClockOffsets, GroupsProcessesByHostAndFlagsOneShiftedAlone) {
  ClockOffsets c;
  for (int i = 0; i < 10; ++i) {
    const std::int64_t t1 = k_t0 + i * 250 * k_ms;
    c.on_reply(exchange(1, "cockpit", "pilcfd-cockpit", t1, 2 * k_ms, 300 * k_us, 0, 300 * k_us));
    c.on_reply(exchange(2, "sim", "pilcfd-sim", t1, 0, 100 * k_us, 0, 100 * k_us));
    c.on_reply(exchange(3, "sim", "pilcfd-test-peer", t1, 500 * k_ms, 100 * k_us, 0, 200 * k_us));
  }
  EXPECT_FALSE(c.of(4));
  ASSERT_TRUE(c.of(1));
  EXPECT_NEAR(c.of(1)->offset_ms, 2.0, 1e-9);
  auto hosts = c.hosts();
  ASSERT_EQ(hosts.size(), 2u);
  EXPECT_EQ(hosts[0].host, "cockpit");
  EXPECT_TRUE(hosts[0].consistent);
  EXPECT_EQ(hosts[1].host, "sim");
  ASSERT_EQ(hosts[1].processes.size(), 2u);
  EXPECT_EQ(hosts[1].processes[0].process, "pilcfd-sim");
  EXPECT_NEAR(hosts[1].estimate.offset_ms, 0.0, 1e-9);  // the process with the smaller uncertainty
  EXPECT_FALSE(hosts[1].consistent) << "one process of the host shifted alone";
}

// A cockpit whose clock is 700 ms behind the monitor's and a sim 40 ms
// ahead: raw L = w_sim - t_cockpit is 740 ms too long; corrected, each
// latency is back to its true value within the uncertainty reported.
TEST(ClockOffsets, MetricsCorrectThePilotLatencyAndTheRoundTrip) {
  constexpr std::uint32_t k_sim = 11, k_cockpit = 22, k_bridge = 33;
  const std::int64_t sim_ahead = 40 * k_ms, cockpit_ahead = -700 * k_ms, bridge_ahead = -30 * k_ms;
  Metrics m(MonitorConfig{}, k_t0);
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::int64_t> there(100 * k_us, 3 * k_ms), back(100 * k_us, 1 * k_ms);
  // Probes first (4 a second for 3 s), as the monitor does while a run starts.
  for (int i = 0; i < 12; ++i) {
    const std::int64_t t1 = k_t0 + i * 250 * k_ms;
    m.on_clock_reply(exchange(k_sim, "sim", "pilcfd-sim", t1, sim_ahead, there(rng), 20 * k_us, back(rng)));
    m.on_clock_reply(exchange(k_cockpit, "cockpit", "pilcfd-cockpit", t1, cockpit_ahead, there(rng), 20 * k_us, back(rng)));
    m.on_clock_reply(exchange(k_bridge, "bridge", "pilcfd-cfd-bridge", t1, bridge_ahead, there(rng), 20 * k_us, back(rng)));
  }
  // Input j sampled at T_j (monitor's clock), reflected by state 2j + 1
  // written 13 ms later; sources written every 20 ms, answered 12 ms later.
  const std::int64_t start = k_t0 + 3000 * k_ms;
  for (int j = 0; j < 200; ++j) {
    const std::int64_t sample = start + j * 20 * k_ms + 2 * k_ms;
    PilotRecord p;
    p.header = HeaderRecord{static_cast<std::uint64_t>(j + 1), 0, sample + k_ms + cockpit_ahead, k_cockpit};
    p.inceptor_sample_wall_ns = sample + cockpit_ahead;
    m.on_pilot(p, sample + 2 * k_ms);
    for (int k = 2 * j; k <= 2 * j + 1; ++k) {
      const std::int64_t wall = start + k * 10 * k_ms + (k == 2 * j + 1 ? 5 * k_ms : 0);
      StateRecord s;
      s.header = HeaderRecord{static_cast<std::uint64_t>(k + 1), k * 10 * k_ms, wall + sim_ahead, k_sim};
      s.pilot_input_sequence = k == 2 * j + 1 ? static_cast<std::uint64_t>(j + 1) : static_cast<std::uint64_t>(j);
      m.on_state(s, wall + 1 * k_ms);
    }
    SourcesRecord src;
    src.header = HeaderRecord{static_cast<std::uint64_t>(j + 1), j * 20 * k_ms, start + j * 20 * k_ms + sim_ahead, k_sim};
    m.on_sources(src, start + j * 20 * k_ms + 2 * k_ms);
    FlowRecord f;
    f.header = HeaderRecord{static_cast<std::uint64_t>(j + 1), 0, start + j * 20 * k_ms + 12 * k_ms + bridge_ahead, k_bridge};
    f.answers_sequence = static_cast<std::uint64_t>(j + 1);
    m.on_flow(f, start + j * 20 * k_ms + 13 * k_ms);
  }
  Snapshot s = m.snapshot(start + 5000 * k_ms);
  // Raw: every latency 740 ms + 13 ms; every round trip 12 - 70 ms < 0.
  EXPECT_NEAR(*s.pilot_latency.p50, 753.0, 1e-9);
  EXPECT_EQ(s.exchange_source.count, 0u);
  EXPECT_EQ(s.exchange_clock_inconsistent, 200u);
  // Corrected: 13 ms and 12 ms, within the stated uncertainty.
  const auto& pl = s.pilot_latency_corrected;
  EXPECT_EQ(pl.values.count, 200u);
  EXPECT_EQ(pl.uncorrected, 0u);
  ASSERT_TRUE(pl.uncertainty);
  EXPECT_GT(*pl.uncertainty, 0.1);  // never a free exact answer: half of each best delay at least
  EXPECT_LT(*pl.uncertainty, 4.0);
  EXPECT_LE(std::abs(*pl.values.p50 - 13.0), *pl.uncertainty);
  EXPECT_LE(std::abs(*pl.values.max - 13.0), *pl.uncertainty);
  const auto& rt = s.exchange_corrected;
  EXPECT_EQ(rt.values.count, 200u);
  EXPECT_LE(std::abs(*rt.values.p50 - 12.0), *rt.uncertainty);
  // The receive-time round trip needs no offsets: 11 ms on the monitor's clock.
  EXPECT_NEAR(*s.exchange_receive.p50, 11.0, 1e-9);

  // monitor.json: clock_offset_ms by host, the corrected figures.
  nlohmann::json j = summary_json(s);
  ASSERT_TRUE(j.contains("clock_offset_ms"));
  const auto& cockpit = j["clock_offset_ms"]["cockpit"];
  EXPECT_LE(std::abs(cockpit["offset"].get<double>() - (-700.0)), cockpit["uncertainty"].get<double>());
  EXPECT_TRUE(cockpit["processes"].contains("pilcfd-cockpit"));
  EXPECT_LE(std::abs(j["clock_offset_ms"]["sim"]["offset"].get<double>() - 40.0),
            j["clock_offset_ms"]["sim"]["uncertainty"].get<double>());
  EXPECT_EQ(j["pilot_latency_corrected_ms"]["count"].get<std::uint64_t>(), 200u);
  EXPECT_TRUE(j["exchange_round_trip_corrected_ms"]["uncertainty"].is_number());
  // /metrics: a gauge per host, in seconds.
  const std::string metrics = prometheus_text(s);
  const std::string gauge = "pilcfd_monitor_clock_offset_seconds{host=\"cockpit\"} ";
  const auto at = metrics.find(gauge);
  ASSERT_NE(at, std::string::npos) << metrics;
  EXPECT_NEAR(std::stod(metrics.substr(at + gauge.size())), -0.7, *pl.uncertainty * 1e-3);
  EXPECT_NE(metrics.find("pilcfd_monitor_clock_offset_uncertainty_seconds{host=\"sim\"} "), std::string::npos);
}

TEST(ClockOffsets, WithoutRepliesNothingIsCorrectedAndTheKeysSayNoData) {
  Metrics m(MonitorConfig{}, k_t0);
  PilotRecord p;
  p.header = HeaderRecord{1, 0, k_t0 + k_ms, 22};
  p.inceptor_sample_wall_ns = k_t0;
  m.on_pilot(p, k_t0 + 2 * k_ms);
  for (int k = 0; k < 2; ++k) {
    StateRecord s;
    s.header = HeaderRecord{static_cast<std::uint64_t>(k + 1), 0, k_t0 + (k + 1) * 10 * k_ms, 11};
    s.pilot_input_sequence = static_cast<std::uint64_t>(k);
    m.on_state(s, k_t0 + (k + 1) * 10 * k_ms);
  }
  Snapshot s = m.snapshot(k_t0 + 100 * k_ms);
  EXPECT_EQ(s.pilot_latency.count, 1u);
  EXPECT_EQ(s.pilot_latency_corrected.values.count, 0u);
  EXPECT_EQ(s.pilot_latency_corrected.uncorrected, 1u);
  nlohmann::json j = summary_json(s);
  EXPECT_TRUE(j["clock_offset_ms"].is_object());
  EXPECT_TRUE(j["clock_offset_ms"].empty());
  EXPECT_TRUE(j["pilot_latency_corrected_ms"]["p50"].is_null());
  EXPECT_TRUE(j["pilot_latency_corrected_ms"]["uncertainty"].is_null());
}
