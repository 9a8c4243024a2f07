#pragma once
// Participant: one per process (or per test actor), on the domain and
// configuration of domain_config.hpp.

#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "pilcfd/net/clock.hpp"

namespace pilcfd::net {

class DomainHandle;  // one Cyclone domain per process and id, shared by its participants

class Participant {
 public:
  // `process_name` identifies the process in Telemetry and headers (its
  // source id is a hash of it). `domain` overrides PILCFD_DDS_DOMAIN.
  explicit Participant(std::string process_name, std::optional<unsigned> domain = std::nullopt);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const std::string& process_name() const { return m_process_name; }
  std::uint32_t source_id() const { return m_source_id; }
  unsigned domain_id() const { return m_domain_id; }
  // Where the configuration came from, for start-up logs.
  const std::string& config_origin() const;

  // The Cyclone entity; for net/ internals only.
  dds_entity_t handle() const { return m_handle; }

  // Records that `topic` carries `type` here; throws TopicTypeError if the
  // name is already in use with another type. Called by Topic<T>.
  void register_topic(const std::string& topic, const std::string& type);

 private:
  std::string m_process_name;
  std::uint32_t m_source_id;
  unsigned m_domain_id;
  std::shared_ptr<DomainHandle> m_domain;
  dds_entity_t m_handle;
  std::mutex m_topics_mutex;
  std::map<std::string, std::string> m_topic_types;
};

}  // namespace pilcfd::net
