#include "pilcfd/net/header.hpp"

namespace pilcfd::net {

std::uint32_t source_id_of(std::string_view process_name) {
  std::uint32_t h = 2166136261u;
  for (unsigned char c : process_name) {
    h ^= c;
    h *= 16777619u;
  }
  return h;
}

void HeaderStamper::stamp(pilcfd_msg_Header& h, Nanoseconds sim_time) {
  h.sequence_number = ++m_sequence;
  h.sim_time_ns = sim_time.count();
  h.source_wall_time_ns = m_clock->now().count();
  h.source_id = m_source_id;
}

SequenceTracker::Entry* SequenceTracker::find(std::uint32_t source_id) {
  for (std::size_t i = 0; i < m_count; ++i) {
    if (m_entries[i].source == source_id) {
      return &m_entries[i];
    }
  }
  if (m_count < std::size(m_entries)) {
    m_entries[m_count] = Entry{source_id, 0};
    return &m_entries[m_count++];
  }
  return nullptr;  // more sources than tracked: gaps of the extra ones are not counted
}

std::uint64_t SequenceTracker::observe(std::uint32_t source_id, std::uint64_t sequence) {
  Entry* e = find(source_id);
  if (e == nullptr) {
    return 0;
  }
  std::uint64_t missing = 0;
  if (e->last != 0 && sequence > e->last + 1) {
    missing = sequence - e->last - 1;
  }
  e->last = sequence;
  m_lost += missing;
  return missing;
}

std::optional<std::uint64_t> SampleFreshness::stale(std::uint64_t writer, std::uint64_t instance,
                                                    std::uint64_t sequence) {
  auto [it, added] = m_newest.try_emplace({writer, instance}, sequence);
  if (added) {
    return std::nullopt;
  }
  if (sequence <= it->second) {
    return it->second;
  }
  it->second = sequence;
  return std::nullopt;
}

}  // namespace pilcfd::net
