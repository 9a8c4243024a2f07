#pragma once
// A [trim_sweep] scenario: level-flight trims at a list of airspeeds instead
// of a flight, each started from the previous converged one. The writer of
// its outputs is output/trim_sweep_output.hpp.

#include <vector>

#include "fdm/trim/trim.hpp"
#include "scenario.hpp"

namespace pilcfd::scenario {

struct SweepPoint {
  double speed_kt = 0.0;
  fdm::TrimResult trim;
};

std::vector<SweepPoint> run_trim_sweep(const Scenario& sc);

}  // namespace pilcfd::scenario
