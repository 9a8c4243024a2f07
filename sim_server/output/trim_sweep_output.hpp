#pragma once
// The outputs of a [trim_sweep] scenario (executive/trim_sweep.hpp): the
// controls, attitudes and power of each trim (trim_sweep.csv) and the
// scenario's checks on the power curve (summary.json), each written into
// place whole (pilcfd::files).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "scenario.hpp"
#include "trim_sweep.hpp"

namespace pilcfd::scenario {

// Writes <dir>/trim_sweep.csv and <dir>/summary.json, each complete or not at all.
nlohmann::json write_trim_sweep(const Scenario& sc, const std::vector<SweepPoint>& points,
                                const std::filesystem::path& dir, double wall_s);

}  // namespace pilcfd::scenario
