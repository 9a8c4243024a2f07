#include "pilcfd/monitor/sequence_streams.hpp"

namespace pilcfd::monitor {

void SequenceStream::open(std::uint64_t sequence) {
  m_seen.reset();
  m_open = true;
  m_lo = sequence;
  m_hi = sequence;
  mark(sequence);
}

Arrival SequenceStream::observe(std::uint64_t s) {
  if (!m_open) {
    open(s);
    return Arrival::First;
  }
  if (s > m_hi) {
    std::uint64_t missing = s - m_hi - 1;
    // The numbers between become "not seen" in the window before s is marked.
    if (s - m_hi >= k_window) {
      m_seen.reset();
    } else {
      for (std::uint64_t k = m_hi + 1; k < s; ++k) m_seen[k % k_window] = false;
    }
    m_gaps += missing;
    m_hi = s;
    mark(s);
    return missing == 0 ? Arrival::InOrder : Arrival::AfterGap;
  }
  if (m_hi - s >= k_window || (s == 1 && seen(1))) {
    ++m_restarts;
    open(s);
    return Arrival::Restart;
  }
  if (seen(s)) {
    ++m_duplicates;
    return Arrival::Duplicate;
  }
  mark(s);
  ++m_out_of_order;
  if (s > m_lo) {
    --m_gaps;  // it was counted missing when a later number arrived
  } else {
    // Earlier than the stream's first sample: the stream now starts at s,
    // and the numbers between s and the old start are missing.
    m_gaps += m_lo - s - 1;
    m_lo = s;
  }
  return Arrival::Late;
}

}  // namespace pilcfd::monitor
