#include "pilcfd/net/participant.hpp"

#include <cstdlib>
#include <map>
#include <mutex>

#include "pilcfd/net/domain_config.hpp"
#include "pilcfd/net/error.hpp"
#include "pilcfd/net/header.hpp"

namespace pilcfd::net {

// Cyclone keeps one domain per id per process: created explicitly with our
// configuration, it lives until deleted, and deleting it deletes every
// participant in it. So the participants of one id share a handle and the
// last one out deletes the domain. The registry is the process-wide mirror
// of Cyclone's own per-process domain table, not application state.
class DomainHandle {
 public:
  DomainHandle(unsigned id, const DomainConfig& cfg) : m_id(id), m_origin(cfg.origin) {
    if (cfg.xml) {
      m_handle = dds_create_domain(id, cfg.xml->c_str());
      if (m_handle < 0) {
        throw NetConfigError("Cyclone DDS refused the " + cfg.origin + ": " +
                             dds_strretcode(m_handle));
      }
    }
  }
  ~DomainHandle() {
    if (m_handle > 0) {
      dds_delete(m_handle);
    }
  }
  DomainHandle(const DomainHandle&) = delete;
  DomainHandle& operator=(const DomainHandle&) = delete;
  const std::string& origin() const { return m_origin; }

  static std::shared_ptr<DomainHandle> acquire(unsigned id) {
    static std::mutex mutex;
    static std::map<unsigned, std::weak_ptr<DomainHandle>> domains;
    std::lock_guard lock(mutex);
    if (auto existing = domains[id].lock()) {
      return existing;
    }
    auto cfg = resolve_domain_config(std::getenv("CYCLONEDDS_URI"));
    auto handle = std::make_shared<DomainHandle>(id, cfg);
    domains[id] = handle;
    return handle;
  }

 private:
  unsigned m_id;
  std::string m_origin;
  dds_entity_t m_handle = 0;
};

Participant::Participant(std::string process_name, std::optional<unsigned> domain)
    : m_process_name(std::move(process_name)),
      m_source_id(source_id_of(m_process_name)),
      m_domain_id(domain ? *domain : domain_id_from_env()),
      m_domain(DomainHandle::acquire(m_domain_id)) {
  m_handle = dds_create_participant(m_domain_id, nullptr, nullptr);
  if (m_handle < 0) {
    throw NetConfigError("dds_create_participant on domain " + std::to_string(m_domain_id) +
                         " failed with the " + m_domain->origin() + ": " + dds_strretcode(m_handle) +
                         " (check the file with Cyclone's tracing: "
                         "<Tracing><Verbosity>config</Verbosity></Tracing>)");
  }
}

Participant::~Participant() { dds_delete(m_handle); }

void Participant::register_topic(const std::string& topic, const std::string& type) {
  std::lock_guard lock(m_topics_mutex);
  auto [it, inserted] = m_topic_types.emplace(topic, type);
  if (!inserted && it->second != type) {
    throw TopicTypeError("topic \"" + topic + "\" already has type " + it->second + " in participant " +
                         m_process_name + "; refusing a second use with type " + type);
  }
}

const std::string& Participant::config_origin() const { return m_domain->origin(); }

}  // namespace pilcfd::net
