#pragma once
// Header stamping: every sample carries a per-writer sequence number, the sim
// time of its data, the source's wall time and the source id.

#include <cstdint>
#include <map>
#include <optional>
#include <string_view>
#include <utility>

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

// Refuses a sample older than one already taken from the same writer and
// instance: a sequence number at or below the newest seen (a replayed,
// duplicated or reordered sample). Keyed by the writer's publication handle
// and the instance handle, so a restarted process (a new writer, sequences
// from 1 again) and the instances of one writer (SimCommand's targets, taken
// instance by instance) each start fresh.
class SampleFreshness {
 public:
  // nullopt for a sample newer than any taken from (writer, instance), which
  // it then remembers; otherwise the newest sequence already taken.
  std::optional<std::uint64_t> stale(std::uint64_t writer, std::uint64_t instance, std::uint64_t sequence);

 private:
  std::map<std::pair<std::uint64_t, std::uint64_t>, std::uint64_t> m_newest;
};

}  // namespace pilcfd::net
