#pragma once
// Distributions of measured values (latencies, periods, staleness) with
// exact percentiles.
//
// Percentile definition (both classes): nearest rank, pilcfd::stats's one
// (common/include/pilcfd/common/percentile.hpp): for n values sorted
// ascending, the value of rank ceil(q * n) (1-based, at least 1): p50 of
// 1..100 is 50, p99 is 99, the maximum is rank n.
//
// RunDistribution keeps every value of the run (up to k_exact_cap, about
// 2.9 hours of a 100 Hz stream, 8 MB), so the summary's percentiles are
// exact. Past the cap it reports from a log-bucket histogram
// (net::StepHistogram, within 1.8 %) and says so (exact() is false).
// Sorting is incremental: new values are sorted and merged on query, so a
// live view that asks twice a second costs O(new log new + n), not a full sort.
//
// RecentDistribution keeps the values of the last `window` (by the time each
// value is stamped with) for the live view.

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include "pilcfd/net/histogram.hpp"

namespace pilcfd::monitor {

class RunDistribution {
 public:
  static constexpr std::size_t k_exact_cap = 1u << 20;

  // Values in milliseconds (every monitored figure is a time; the histogram
  // fallback spans 1e-4 .. 1e5 ms). Non-finite or negative values are
  // refused (returns false) and never recorded.
  bool record(double value);
  std::optional<double> percentile(double q) const;
  std::optional<double> max() const;
  std::optional<double> mean() const;
  std::uint64_t count() const { return m_count; }
  bool exact() const { return m_count <= k_exact_cap; }

 private:
  void settle() const;
  mutable std::vector<double> m_sorted;
  mutable std::vector<double> m_tail;
  net::StepHistogram m_histogram;  // fed in seconds (value_ms * 1e-3)
  std::uint64_t m_count = 0;
  double m_sum = 0.0;
  double m_max = 0.0;
};

class RecentDistribution {
 public:
  explicit RecentDistribution(std::int64_t window_ns) : m_window_ns(window_ns) {}
  void record(std::int64_t t_ns, double value);
  // Drops values older than now - window, then the percentile of the rest.
  std::optional<double> percentile(std::int64_t now_ns, double q);
  std::size_t count(std::int64_t now_ns);

 private:
  void expire(std::int64_t now_ns);
  std::int64_t m_window_ns;
  std::deque<std::pair<std::int64_t, double>> m_values;
  std::vector<double> m_scratch;
};

}  // namespace pilcfd::monitor
