#pragma once
#include <filesystem>

#include "fdm/aircraft/aircraft_config.hpp"

namespace pilcfd::fdm::test {

inline std::filesystem::path uh60a_dir() { return std::filesystem::path(PILCFD_SOURCE_DIR) / "data" / "uh60a"; }

inline const AircraftConfig& uh60a() {
  static const AircraftConfig cfg = load_aircraft(uh60a_dir());
  return cfg;
}

}  // namespace pilcfd::fdm::test
