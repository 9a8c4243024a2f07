#include "pilcfd/monitor/clock_offsets.hpp"

#include <algorithm>
#include <cmath>

namespace pilcfd::monitor {

bool OffsetEstimator::add(std::int64_t t1_ns, std::int64_t t2_ns, std::int64_t t3_ns, std::int64_t t4_ns) {
  // In doubles only after the differences: the stamps are ~1e18 ns apart
  // from nothing, their differences small and exact in int64.
  const std::int64_t there = t2_ns - t1_ns, back = t3_ns - t4_ns;
  const std::int64_t delay = (t4_ns - t1_ns) - (t3_ns - t2_ns);
  if (delay < 0 || t3_ns < t2_ns || t4_ns < t1_ns) {
    ++m_refused;
    return false;
  }
  ++m_exchanges;
  m_window.push_back({(static_cast<double>(there) + static_cast<double>(back)) / 2.0, static_cast<double>(delay)});
  if (m_window.size() > k_window) m_window.pop_front();

  std::vector<Exchange> by_delay(m_window.begin(), m_window.end());
  std::sort(by_delay.begin(), by_delay.end(), [](const Exchange& a, const Exchange& b) { return a.delay_ns < b.delay_ns; });
  const std::size_t n = std::min(k_spread, by_delay.size());
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i) mean += by_delay[i].offset_ns;
  mean /= static_cast<double>(n);
  double var = 0;
  for (std::size_t i = 0; i < n; ++i) var += (by_delay[i].offset_ns - mean) * (by_delay[i].offset_ns - mean);
  const double spread_ns = n > 1 ? std::sqrt(var / static_cast<double>(n - 1)) : 0.0;

  OffsetEstimate e;
  e.offset_ms = by_delay.front().offset_ns * 1e-6;
  e.delay_ms = by_delay.front().delay_ns * 1e-6;
  e.spread_ms = spread_ns * 1e-6;
  e.uncertainty_ms = e.delay_ms / 2.0 + e.spread_ms;
  e.window = m_window.size();
  m_estimate = e;
  return true;
}

void ClockOffsets::on_reply(const ClockReplyRecord& r) {
  Replier& p = m_repliers[r.replier_id];
  p.host = r.host;
  p.process = r.process;
  p.estimator.add(r.t1_ns, r.t2_ns, r.t3_ns, r.t4_ns);
}

std::optional<OffsetEstimate> ClockOffsets::of(std::uint32_t source_id) const {
  auto it = m_repliers.find(source_id);
  if (it == m_repliers.end()) return std::nullopt;
  return it->second.estimator.estimate();
}

std::vector<ClockOffsets::HostOffset> ClockOffsets::hosts() const {
  std::map<std::string, HostOffset> by_host;
  for (const auto& [id, r] : m_repliers) {
    if (!r.estimator.estimate()) continue;
    HostOffset& h = by_host[r.host];
    h.host = r.host;
    h.processes.push_back({r.process, id, *r.estimator.estimate(), r.estimator.exchanges(), r.estimator.refused()});
  }
  std::vector<HostOffset> out;
  for (auto& [name, h] : by_host) {
    std::sort(h.processes.begin(), h.processes.end(),
              [](const ProcessOffset& a, const ProcessOffset& b) { return a.process < b.process; });
    const auto best = std::min_element(h.processes.begin(), h.processes.end(), [](const auto& a, const auto& b) {
      return a.estimate.uncertainty_ms < b.estimate.uncertainty_ms;
    });
    h.estimate = best->estimate;
    for (const auto& p : h.processes) {
      if (std::abs(p.estimate.offset_ms - h.estimate.offset_ms) > p.estimate.uncertainty_ms + h.estimate.uncertainty_ms) {
        h.consistent = false;
      }
    }
    out.push_back(std::move(h));
  }
  return out;
}

}  // namespace pilcfd::monitor
