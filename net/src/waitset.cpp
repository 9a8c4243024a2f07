#include <cstring>

#include "pilcfd/net/entities.hpp"

namespace pilcfd::net {

ReaderBase::ReaderBase(Participant& p, std::string topic_name, std::string type_name)
    : m_topic_name(std::move(topic_name)), m_type_name(std::move(type_name)) {
  m_publications = Entity(check(dds_create_reader(p.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION,
                                                  nullptr, nullptr),
                                "dds_create_reader(DCPSPublication)"));
}

void ReaderBase::create(dds_entity_t participant, dds_entity_t topic, QosProfile profile) {
  m_reader = Entity(check(dds_create_reader(participant, topic, Qos(profile).get(), nullptr),
                          "dds_create_reader"));
  m_condition = Entity(check(dds_create_readcondition(m_reader.get(), DDS_ANY_STATE),
                             "dds_create_readcondition"));
  m_waitset = Entity(check(dds_create_waitset(participant), "dds_create_waitset"));
  check(dds_waitset_attach(m_waitset.get(), m_condition.get(), 0), "dds_waitset_attach");
}

void ReaderBase::poll_type_mismatches() {
  constexpr std::size_t k_batch = 8;
  for (;;) {
    void* buf[k_batch] = {};
    dds_sample_info_t info[k_batch];
    dds_return_t n = check(dds_take(m_publications.get(), buf, info, k_batch, k_batch),
                           "dds_take(DCPSPublication)");
    for (dds_return_t i = 0; i < n; ++i) {
      if (!info[i].valid_data) {
        continue;
      }
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(buf[i]);
      if (ep->topic_name != nullptr && ep->type_name != nullptr && m_topic_name == ep->topic_name &&
          m_type_name != ep->type_name) {
        std::string key(reinterpret_cast<const char*>(ep->key.v), sizeof(ep->key.v));
        if (m_mismatched_writers.insert(key).second) {
          ++m_counters.type_mismatches;
          m_counters.last_rejection = "writer of type " + std::string(ep->type_name) + " on topic " +
                                      m_topic_name + " (this reader expects " + m_type_name + ")";
        }
      }
    }
    if (n > 0) {
      dds_return_loan(m_publications.get(), buf, n);
    }
    if (static_cast<std::size_t>(n) < k_batch) {
      return;
    }
  }
}

std::uint32_t ReaderBase::matched_writers() const {
  dds_subscription_matched_status_t st{};
  check(dds_get_subscription_matched_status(m_reader.get(), &st), "dds_get_subscription_matched_status");
  return st.current_count;
}

bool ReaderBase::wait_for_writers(std::uint32_t n, std::chrono::milliseconds timeout) const {
  auto until = std::chrono::steady_clock::now() + timeout;
  while (matched_writers() < n) {
    if (std::chrono::steady_clock::now() > until) {
      return false;
    }
    dds_sleepfor(DDS_MSECS(5));
  }
  return true;
}

bool ReaderBase::wait(std::chrono::nanoseconds timeout) const {
  dds_attach_t xs[1];
  dds_return_t n = check(dds_waitset_wait(m_waitset.get(), xs, 1, timeout.count()), "dds_waitset_wait");
  return n > 0;
}

WaitSet::WaitSet(Participant& p)
    : m_waitset(check(dds_create_waitset(p.handle()), "dds_create_waitset")),
      m_guard(check(dds_create_guardcondition(p.handle()), "dds_create_guardcondition")) {
  check(dds_waitset_attach(m_waitset.get(), m_guard.get(), -1), "dds_waitset_attach(guard)");
}

void WaitSet::attach(const ReaderBase& reader, std::intptr_t tag) {
  if (tag < 0) {
    throw std::invalid_argument("WaitSet::attach: tags must be non-negative (-1 is the wake guard)");
  }
  check(dds_waitset_attach(m_waitset.get(), reader.read_condition(), tag), "dds_waitset_attach");
  ++m_attached;
}

std::vector<std::intptr_t> WaitSet::wait(std::chrono::nanoseconds timeout) {
  std::vector<dds_attach_t> xs(m_attached + 1);
  dds_return_t n = check(dds_waitset_wait(m_waitset.get(), xs.data(), xs.size(), timeout.count()),
                         "dds_waitset_wait");
  std::vector<std::intptr_t> tags;
  for (dds_return_t i = 0; i < n; ++i) {
    if (xs[static_cast<std::size_t>(i)] == -1) {
      bool triggered = false;
      dds_take_guardcondition(m_guard.get(), &triggered);
    } else {
      tags.push_back(static_cast<std::intptr_t>(xs[static_cast<std::size_t>(i)]));
    }
  }
  return tags;
}

void WaitSet::wake() { check(dds_set_guardcondition(m_guard.get(), true), "dds_set_guardcondition"); }

}  // namespace pilcfd::net
