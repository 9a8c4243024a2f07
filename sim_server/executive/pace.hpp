#pragma once
// How a run is paced against the wall clock (docs/scenarios.md):
//   lockstep   as fast as it computes; a coupled run waits for every CFD reply
//   realtime   one flight-model step per 10 ms of wall time, never waiting for the CFD
//   scaled:F   lockstep, paced to F x real time (F < 1: slow motion)
// The flight itself never sees the pace: every pace flies the same steps.

#include <string>

namespace pilcfd::scenario {

struct Pace {
  enum Kind { lockstep, realtime, scaled } kind = lockstep;
  double factor = 1.0;  // wall-clock speed-up of realtime (1) and scaled (F)
  std::string text = "lockstep";
  // Coupled runs wait for each CFD reply in lockstep and scaled pacing.
  bool waits_for_cfd() const { return kind != realtime; }
  bool paced() const { return kind != lockstep; }
};

// Parses "lockstep", "realtime" or "scaled:F" (F within [0.01, 1000]);
// throws std::invalid_argument naming the allowed forms.
Pace parse_pace(const std::string& text);

}  // namespace pilcfd::scenario
