#include "pilcfd/net/participant.hpp"

#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <vector>

#include "pilcfd/net/domain_config.hpp"
#include "pilcfd/net/error.hpp"
#include "pilcfd/net/header.hpp"

namespace pilcfd::net {

namespace {

// Cyclone says why it refused a configuration (a security document it could not verify, a
// key it does not support, a file it could not open) only in its log, and returns a bare
// DDS_RETCODE_ERROR. While a domain or participant is made, its log goes through this sink:
// every line is still printed on stderr (as "cyclonedds: ...", without Cyclone's time
// stamp), and the error lines are kept for the exception. Cyclone's log sink is
// process-wide: one capture at a time (creations in two threads wait for each other), and
// lines of other domains in that window pass through too (printed as ever).
class CycloneLogCapture {
 public:
  CycloneLogCapture() : m_one_at_a_time(s_mutex) { dds_set_log_sink(&CycloneLogCapture::sink, this); }
  ~CycloneLogCapture() { dds_set_log_sink(nullptr, nullptr); }  // back to Cyclone's default (stderr)
  CycloneLogCapture(const CycloneLogCapture&) = delete;
  CycloneLogCapture& operator=(const CycloneLogCapture&) = delete;

  // The error lines, joined by "; ".
  std::string errors() const {
    std::lock_guard lock(m_mutex);
    std::string out;
    for (const auto& e : m_errors) {
      out += (out.empty() ? "" : "; ") + e;
    }
    return out;
  }

 private:
  static void sink(void* self, const dds_log_data_t* d) {
    // The sink gets the message without Cyclone's time / thread header.
    std::string line(d->message, d->size);
    while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) {
      line.pop_back();
    }
    std::fprintf(stderr, "cyclonedds: %s\n", line.c_str());
    if ((d->priority & (DDS_LC_ERROR | DDS_LC_FATAL)) == 0) {
      return;
    }
    auto* c = static_cast<CycloneLogCapture*>(self);
    std::lock_guard lock(c->m_mutex);
    c->m_errors.push_back(std::move(line));
  }

  static inline std::mutex s_mutex;  // held by the capture in progress
  std::lock_guard<std::mutex> m_one_at_a_time;
  mutable std::mutex m_mutex;
  std::vector<std::string> m_errors;
};

std::string cyclone_said(const CycloneLogCapture& log) {
  auto e = log.errors();
  return e.empty() ? std::string() : "; Cyclone said: " + e;
}

}  // namespace

// Cyclone keeps one domain per id per process: created explicitly with our
// configuration, it lives until deleted, and deleting it deletes every
// participant in it. So the participants of one id share a handle and the
// last one out deletes the domain. The registry is the process-wide mirror
// of Cyclone's own per-process domain table, not application state.
class DomainHandle {
 public:
  DomainHandle(unsigned id, const DomainConfig& cfg) : m_id(id), m_origin(cfg.origin) {
    if (cfg.xml) {
      CycloneLogCapture log;
      m_handle = dds_create_domain(id, cfg.xml->c_str());
      if (m_handle < 0) {
        throw NetConfigError("Cyclone DDS refused the " + cfg.origin + ": " +
                             dds_strretcode(m_handle) + cyclone_said(log));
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
  // A <Security> element is read here: its files, the signatures of the governance and
  // permissions and the identity's key are checked when the participant is made.
  CycloneLogCapture log;
  m_handle = dds_create_participant(m_domain_id, nullptr, nullptr);
  if (m_handle < 0) {
    throw NetConfigError("dds_create_participant on domain " + std::to_string(m_domain_id) +
                         " failed with the " + m_domain->origin() + ": " + dds_strretcode(m_handle) +
                         cyclone_said(log) +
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
