#pragma once
// Percentiles of recorded values, by one definition everywhere (the solver,
// the bridge, the cockpit, the monitor and the benches report the same
// figure for the same samples).
//
// Nearest rank: for n values sorted ascending, the q-percentile (0 < q <= 1)
// is the value of rank ceil(q * n), 1-based and at least 1: p50 of 1..100 is
// 50, p99 is 99, q = 1 the maximum.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

namespace pilcfd::stats {

// The 0-based index of the nearest-rank q-percentile among n > 0 values.
inline std::size_t nearest_rank_index(std::size_t n, double q) {
  const double r = std::ceil(q * static_cast<double>(n));
  const auto rank = r < 1.0 ? std::size_t{1} : static_cast<std::size_t>(r);
  return std::min(rank, n) - 1;
}

// The q-percentile of `values`, reordering them (nth_element); nullopt when empty.
inline std::optional<double> percentile_in_place(std::vector<double>& values, double q) {
  if (values.empty()) return std::nullopt;
  const std::size_t i = nearest_rank_index(values.size(), q);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(i), values.end());
  return values[i];
}

// The q-percentile of a copy of `values`; `empty` when there are none.
inline double percentile(std::vector<double> values, double q, double empty = 0.0) {
  return percentile_in_place(values, q).value_or(empty);
}

}  // namespace pilcfd::stats
