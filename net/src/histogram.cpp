#include "pilcfd/net/histogram.hpp"

#include <algorithm>
#include <cmath>

namespace pilcfd::net {

void StepHistogram::record(double seconds) {
  if (!(seconds >= 0.0)) {
    return;  // NaN or negative: a broken measurement is not a step time
  }
  int b = 0;
  if (seconds > k_min_s) {
    b = static_cast<int>(std::floor(std::log10(seconds / k_min_s) * k_per_decade));
    b = std::clamp(b, 0, k_buckets - 1);
  }
  ++m_counts[static_cast<std::size_t>(b)];
  ++m_count;
  m_max = std::max(m_max, seconds);
}

double StepHistogram::percentile(double q) const {
  if (m_count == 0) {
    return 0.0;
  }
  auto rank = static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(m_count)));
  rank = std::max<std::uint64_t>(rank, 1);
  std::uint64_t seen = 0;
  for (int b = 0; b < k_buckets; ++b) {
    seen += m_counts[static_cast<std::size_t>(b)];
    if (seen >= rank) {
      // Geometric centre of the bucket, never above the true maximum.
      double centre = k_min_s * std::pow(10.0, (b + 0.5) / k_per_decade);
      return std::min(centre, m_max);
    }
  }
  return m_max;
}

void StepHistogram::reset() {
  m_counts.fill(0);
  m_count = 0;
  m_max = 0.0;
}

}  // namespace pilcfd::net
