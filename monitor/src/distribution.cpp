#include "pilcfd/monitor/distribution.hpp"

#include <algorithm>
#include <cmath>

#include "pilcfd/common/percentile.hpp"

namespace pilcfd::monitor {

bool RunDistribution::record(double value) {
  if (!std::isfinite(value) || value < 0.0) {
    return false;
  }
  if (m_count < k_exact_cap) {
    m_tail.push_back(value);
  } else if (m_count == k_exact_cap) {
    // Past the cap the histogram answers; the exact copy is no longer needed.
    m_sorted = {};
    m_tail = {};
  }
  m_histogram.record(value * 1e-3);
  ++m_count;
  m_sum += value;
  m_max = std::max(m_max, value);
  return true;
}

void RunDistribution::settle() const {
  if (m_tail.empty()) {
    return;
  }
  std::sort(m_tail.begin(), m_tail.end());
  auto middle = static_cast<std::ptrdiff_t>(m_sorted.size());
  m_sorted.insert(m_sorted.end(), m_tail.begin(), m_tail.end());
  std::inplace_merge(m_sorted.begin(), m_sorted.begin() + middle, m_sorted.end());
  m_tail.clear();
}

std::optional<double> RunDistribution::percentile(double q) const {
  if (m_count == 0) {
    return std::nullopt;
  }
  if (!exact()) {
    return m_histogram.percentile(q) * 1e3;
  }
  settle();
  return m_sorted[stats::nearest_rank_index(m_sorted.size(), q)];
}

std::optional<double> RunDistribution::max() const {
  return m_count == 0 ? std::nullopt : std::optional<double>(m_max);
}

std::optional<double> RunDistribution::mean() const {
  return m_count == 0 ? std::nullopt : std::optional<double>(m_sum / static_cast<double>(m_count));
}

void RecentDistribution::record(std::int64_t t_ns, double value) {
  if (std::isfinite(value)) {
    m_values.emplace_back(t_ns, value);
  }
}

void RecentDistribution::expire(std::int64_t now_ns) {
  while (!m_values.empty() && m_values.front().first < now_ns - m_window_ns) {
    m_values.pop_front();
  }
}

std::optional<double> RecentDistribution::percentile(std::int64_t now_ns, double q) {
  expire(now_ns);
  m_scratch.clear();
  for (const auto& [t, v] : m_values) {
    m_scratch.push_back(v);
  }
  return stats::percentile_in_place(m_scratch, q);
}

std::size_t RecentDistribution::count(std::int64_t now_ns) {
  expire(now_ns);
  return m_values.size();
}

}  // namespace pilcfd::monitor
