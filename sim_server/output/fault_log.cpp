#include "fault_log.hpp"

namespace pilcfd::scenario {

nlohmann::json fault_json(const FaultRecord& r) {
  return {{"kind", r.kind}, {"t_s", r.t_s}, {"detected_after_s", r.detected_after_s}, {"action", r.action}};
}

nlohmann::json FaultLog::to_json() const {
  nlohmann::json a = nlohmann::json::array();
  for (const FaultRecord& r : m_records) a.push_back(fault_json(r));
  return a;
}

}  // namespace pilcfd::scenario
