#pragma once
// A [trim_sweep] scenario: level-flight trims at a list of airspeeds, with
// the controls, attitudes and power of each (trim_sweep.csv) and the
// scenario's checks on the power curve (summary.json).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "fdm/trim/trim.hpp"
#include "scenario.hpp"

namespace pilcfd::scenario {

struct SweepPoint {
  double speed_kt = 0.0;
  fdm::TrimResult trim;
};

std::vector<SweepPoint> run_trim_sweep(const Scenario& sc);
// Writes <dir>/trim_sweep.csv and <dir>/summary.json, each complete or not at all.
nlohmann::json write_trim_sweep(const Scenario& sc, const std::vector<SweepPoint>& points,
                                const std::filesystem::path& dir, double wall_s);

}  // namespace pilcfd::scenario
