#pragma once
// Pacing of pilcfd-sim measured from outside its process: the receive times
// of AircraftState on a DDS reader in another process (the test, or the
// pilcfd-pacing-probe benchmark tool), for the free-flight samples of one
// run. Nothing here reads the simulator's own clock or its summary: the
// periods are this process's steady clock between arrivals, the loss comes
// from the header sequence numbers, and the latency from the header's source
// wall time (CLOCK_MONOTONIC, shared by the processes of one host).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "pilcfd/net/entities.hpp"

namespace pilcfd::test {

struct PacingSample {
  std::int64_t received_ns = 0;  // steady clock of the receiving process
  std::int64_t source_wall_ns = 0;
  std::int64_t sim_time_ns = 0;
  std::uint64_t sequence = 0;
};

struct PacingStats {
  std::size_t samples = 0;
  std::uint64_t lost = 0;              // sequence gaps among the recorded samples
  double mean_period_s = 0.0;          // wall time between the first and the last over the steps between them
  double sim_rate = 0.0;               // sim seconds per wall second over the same span
  double p50_s = 0.0, p95_s = 0.0, max_s = 0.0;  // receive intervals of consecutive samples
  double jitter_s = 0.0;               // their standard deviation
  double latency_p50_s = 0.0, latency_p95_s = 0.0;  // receive time minus source write time
};

inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

inline PacingStats pacing_stats(const std::vector<PacingSample>& s) {
  PacingStats st;
  st.samples = s.size();
  if (s.size() < 2) return st;
  std::vector<double> gaps;
  std::vector<double> latency;
  for (std::size_t i = 0; i < s.size(); ++i) {
    latency.push_back(1e-9 * static_cast<double>(s[i].received_ns - s[i].source_wall_ns));
    if (i == 0) continue;
    const std::uint64_t dseq = s[i].sequence - s[i - 1].sequence;
    st.lost += dseq > 1 ? dseq - 1 : 0;
    if (dseq == 1) gaps.push_back(1e-9 * static_cast<double>(s[i].received_ns - s[i - 1].received_ns));
  }
  const double wall = 1e-9 * static_cast<double>(s.back().received_ns - s.front().received_ns);
  const double steps = static_cast<double>(s.back().sequence - s.front().sequence);
  st.mean_period_s = wall / steps;
  st.sim_rate = 1e-9 * static_cast<double>(s.back().sim_time_ns - s.front().sim_time_ns) / wall;
  st.p50_s = quantile(gaps, 0.5);
  st.p95_s = quantile(gaps, 0.95);
  st.max_s = gaps.empty() ? 0.0 : *std::max_element(gaps.begin(), gaps.end());
  double mean = 0.0;
  for (double g : gaps) mean += g / static_cast<double>(gaps.size());
  double var = 0.0;
  for (double g : gaps) var += (g - mean) * (g - mean) / static_cast<double>(gaps.size());
  st.jitter_s = std::sqrt(var);
  st.latency_p50_s = quantile(latency, 0.5);
  st.latency_p95_s = quantile(latency, 0.95);
  return st;
}

// Records the free-flight AircraftState samples of one run: from the first
// free-flight sample until the phase ends or nothing arrives for `quiet`.
// The reader sleeps on its WaitSet between arrivals.
inline std::vector<PacingSample> record_free_flight(net::Reader<msg::AircraftState>& reader, const net::Clock& clock,
                                                    std::chrono::milliseconds start_timeout,
                                                    std::chrono::milliseconds quiet) {
  std::vector<PacingSample> out;
  bool started = false;
  bool ended = false;
  auto last = clock.now();
  const auto begin = clock.now();
  while (!ended) {
    const auto limit = started ? quiet : start_timeout;
    const bool data = reader.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(limit));
    const auto now = clock.now();
    reader.take([&](const msg::AircraftState& a) {
      if (a.phase == pilcfd_msg_PHASE_ENDED) ended = true;
      if (a.phase != pilcfd_msg_PHASE_FREE_FLIGHT || ended) return;
      started = true;
      out.push_back({now.count(), a.header.source_wall_time_ns, a.header.sim_time_ns, a.header.sequence_number});
    });
    if (data) last = now;
    if (!data && (started ? now - last >= quiet : now - begin >= start_timeout)) break;
  }
  return out;
}

}  // namespace pilcfd::test
