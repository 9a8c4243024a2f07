#pragma once
// Header stamping: every sample carries a per-writer sequence number, the sim
// time of its data, the source's wall time and the source id.

#include <cstdint>
#include <string_view>

#include "header.h"
#include "pilcfd/net/clock.hpp"

namespace pilcfd::net {

// A stable 32-bit id for a process name (FNV-1a), so headers stay small and
// the monitor can map ids back to the names in Telemetry.
std::uint32_t source_id_of(std::string_view process_name);

class HeaderStamper {
 public:
  HeaderStamper(const Clock& wall_clock, std::uint32_t source_id)
      : m_clock(&wall_clock), m_source_id(source_id) {}
  // Fills `h` for the next sample: sequence 1, 2, ...
  void stamp(pilcfd_msg_Header& h, Nanoseconds sim_time);
  std::uint64_t last_sequence() const { return m_sequence; }

 private:
  const Clock* m_clock;
  std::uint32_t m_source_id;
  std::uint64_t m_sequence = 0;
};

// Tracks sequence numbers per source and counts the samples never seen.
class SequenceTracker {
 public:
  // Returns the number of samples missing before this one (0 when in order).
  // A sequence at or below the last one (a restarted source) restarts the count.
  std::uint64_t observe(std::uint32_t source_id, std::uint64_t sequence);
  std::uint64_t lost() const { return m_lost; }

 private:
  struct Entry {
    std::uint32_t source;
    std::uint64_t last;
  };
  Entry* find(std::uint32_t source_id);
  Entry m_entries[16]{};
  std::size_t m_count = 0;
  std::uint64_t m_lost = 0;
};

}  // namespace pilcfd::net
