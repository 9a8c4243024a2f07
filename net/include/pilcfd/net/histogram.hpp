#pragma once
// Step-time histogram: logarithmic buckets from 100 ns to 100 s, 64 per
// decade (a bucket spans 3.7 %, so a percentile is within 1.8 % of the true
// value), fixed memory, O(1) record. The maximum is kept exactly.

#include <array>
#include <cstdint>

namespace pilcfd::net {

class StepHistogram {
 public:
  static constexpr int k_per_decade = 64;
  static constexpr int k_decades = 9;  // 1e-7 .. 1e2 s
  static constexpr double k_min_s = 1e-7;
  static constexpr int k_buckets = k_per_decade * k_decades;

  void record(double seconds);
  // The q-quantile (0 < q <= 1) of the recorded values, s; 0 when empty.
  double percentile(double q) const;
  double max() const { return m_max; }
  std::uint64_t count() const { return m_count; }
  void reset();

 private:
  std::array<std::uint64_t, k_buckets> m_counts{};
  std::uint64_t m_count = 0;
  double m_max = 0.0;
};

}  // namespace pilcfd::net
