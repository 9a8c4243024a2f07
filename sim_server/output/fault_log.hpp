#pragma once
// The faults a run saw and what it did about each: summary.json `faults`, a
// list of {kind, t_s, detected_after_s, action} in the order they happened
// (docs/coupling.md "Faults", docs/deploy.md "Faults"). A run with no fault
// writes an empty list.
//
//   kind              what went wrong, as the recorder saw it:
//                       cfd_link_stale     (realtime) the CFD's flow aged past the
//                                          staleness limit or the CFD fell silent
//                       cfd_reply_refused  a reply that could not be flown
//                       cfd_failed         a reply saying the CFD failed its step, or
//                                          (the launcher) the CFD side ended badly
//                       bridge_lost        (lockstep) no reply within the timeout:
//                                          no more requests
//                       pilot_input_lost   (piloted) PilotInput older than the pilot timeout
//                       solver_rank_died, bridge_died   (the launcher) from mpirun's report
//   t_s               the sim time the fault began: the newest message's
//                     arrival as the recorder saw it (a refused reply's own)
//   detected_after_s  wall-clock seconds from then until the action
//   action            own_inflow, resumed_coupling, inceptor_hold,
//                     pilot_resumed, cluster_stopped
// Plain: the caller measures the times (no clock here).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pilcfd::scenario {

struct FaultRecord {
  std::string kind;
  double t_s = 0.0;
  double detected_after_s = 0.0;
  std::string action;
};

class FaultLog {
 public:
  void add(FaultRecord r) { m_records.push_back(std::move(r)); }
  const std::vector<FaultRecord>& records() const { return m_records; }
  nlohmann::json to_json() const;

 private:
  std::vector<FaultRecord> m_records;
};

nlohmann::json fault_json(const FaultRecord& r);

}  // namespace pilcfd::scenario
