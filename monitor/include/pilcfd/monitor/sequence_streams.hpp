#pragma once
// Sequence accounting per stream (one topic from one source): gaps, late
// (out-of-order) arrivals, duplicates and restarts.
//
// Rules, for a stream whose highest sequence seen so far is `hi`:
//   - the first sample opens the stream; numbers before it are not gaps
//     (the monitor started late);
//   - s > hi + 1: the s - hi - 1 numbers between are counted as gaps;
//   - s < hi, not seen before, within the last k_window numbers: it was
//     counted as a gap and has now arrived late: gaps - 1, out_of_order + 1
//     (below the stream's first number: the stream now starts at s and the
//     numbers between are gaps);
//   - s already seen: a duplicate, except s = 1, which is a restarted source
//     (a writer numbers from 1); s older than k_window below hi is also a
//     restart. A restart reopens the stream at s; the gaps counted so far stay.
// So `gaps` = (hi - first + 1) - distinct numbers seen, per stream since
// its last restart: the number of sequence numbers that never arrived valid: a
// sample lost in transport or one the reader rejected (counted there too).

#include <bitset>
#include <cstdint>
#include <map>
#include <utility>

namespace pilcfd::monitor {

enum class Arrival { First, InOrder, AfterGap, Late, Duplicate, Restart };

class SequenceStream {
 public:
  static constexpr std::uint64_t k_window = 1024;
  Arrival observe(std::uint64_t sequence);
  std::uint64_t gaps() const { return m_gaps; }
  std::uint64_t out_of_order() const { return m_out_of_order; }
  std::uint64_t duplicates() const { return m_duplicates; }
  std::uint64_t restarts() const { return m_restarts; }
  std::uint64_t highest() const { return m_hi; }

 private:
  void open(std::uint64_t sequence);
  bool seen(std::uint64_t s) const { return m_seen[s % k_window]; }
  void mark(std::uint64_t s) { m_seen[s % k_window] = true; }
  std::bitset<k_window> m_seen;
  bool m_open = false;
  std::uint64_t m_lo = 0;  // first number of the stream (since the last restart)
  std::uint64_t m_hi = 0;
  std::uint64_t m_gaps = 0;
  std::uint64_t m_out_of_order = 0;
  std::uint64_t m_duplicates = 0;
  std::uint64_t m_restarts = 0;
};

// The streams of one topic, by source id.
class TopicSequences {
 public:
  Arrival observe(std::uint32_t source_id, std::uint64_t sequence) { return m_streams[source_id].observe(sequence); }
  std::uint64_t gaps() const { return sum(&SequenceStream::gaps); }
  std::uint64_t out_of_order() const { return sum(&SequenceStream::out_of_order); }
  std::uint64_t duplicates() const { return sum(&SequenceStream::duplicates); }
  std::uint64_t restarts() const { return sum(&SequenceStream::restarts); }
  std::size_t sources() const { return m_streams.size(); }

 private:
  std::uint64_t sum(std::uint64_t (SequenceStream::*f)() const) const {
    std::uint64_t n = 0;
    for (const auto& [id, s] : m_streams) n += (s.*f)();
    return n;
  }
  std::map<std::uint32_t, SequenceStream> m_streams;
};

}  // namespace pilcfd::monitor
