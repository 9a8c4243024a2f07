#pragma once
// Which part of the product reads each entry of a scenario file: one table,
// used by both readers, the flight side (sim_server/scenario/scenario.cpp:
// pilcfd-sim and the launcher) and the CFD side
// (cfd_cluster/config/case_config.cpp: pilcfd-cfd-solver, pilcfd-cfd-bridge,
// the launcher). Each reader reads strictly what it owns and leaves the rest
// to the other (leave_to_other_reader); an entry in no row is unknown to both
// and refused by config::Table::finish. [environment] is split key by key
// (the second table). docs/scenario-cfd.md lists the sections with their
// keys; docs/scenarios.md the flight side's.
//
// A reader names a section or an [environment] key through section() /
// environment_key(), which are consteval: a name missing from the tables
// does not compile, so the tables hold every entry either reader reads.

#include <array>
#include <string_view>

namespace pilcfd::config {
class Table;
}

namespace pilcfd::scenario_file {

enum class Owner {
  flight,  // the flight side checks every key; the CFD side may read some for its start-up checks
  cfd,     // the CFD side checks every key; the flight side leaves it
  shared,  // split key by key (the [environment] table below)
  both,    // an [environment] key both sides read
};

struct Entry {
  std::string_view name;
  Owner owner;
  std::string_view what;
};

// The top level of a scenario file.
inline constexpr std::array k_sections{
    Entry{"name", Owner::flight, "the scenario's name: run folder, summary.json"},
    Entry{"description", Owner::flight, "one line for people, echoed into summary.json"},
    Entry{"aircraft", Owner::flight, "aircraft data folder and loading (the CFD reads the rotor of a coupled case)"},
    Entry{"environment", Owner::shared, "air, ground, wind, geodetic origin (keys split below)"},
    Entry{"initial", Owner::flight, "the trimmed start (the CFD places a coupled case's rotor with it)"},
    Entry{"phases", Owner::flight, "freeze and free-flight durations"},
    Entry{"controller", Owner::flight, "position hold, trajectory or piloted"},
    Entry{"trajectory", Owner::flight, "the reference path of controller.mode = \"trajectory\""},
    Entry{"disturbances", Owner::flight, "gust fronts (wind steps)"},
    Entry{"coupling", Owner::flight,
          "how the flight model and the CFD exchange (the CFD reads mode, the exchange and the disk's shape)"},
    Entry{"checks", Owner::flight, "the scenario's own pass/fail in summary.json"},
    Entry{"trim_sweep", Owner::flight, "level-flight trims at several speeds instead of a flight"},
    Entry{"output", Owner::flight, "the flight's time history (rate_hz)"},
    Entry{"cfd", Owner::cfd, "grid, numerics, boundaries and output of the CFD"},
    Entry{"geometry", Owner::cfd, "solid bodies in the CFD domain (ground, box, ship, step)"},
    Entry{"sources", Owner::cfd, "a standalone CFD run's prescribed momentum sources"},
};

// The keys of [environment].
inline constexpr std::array k_environment_keys{
    Entry{"altitude_ft", Owner::flight, "MSL altitude of the origin (the CFD reads it for a coupled case's ground)"},
    Entry{"ground_altitude_ft", Owner::flight, "flat ground, MSL (the CFD reads it to place a coupled rotor)"},
    Entry{"latitude_deg", Owner::flight, "geodetic origin, for image generators"},
    Entry{"longitude_deg", Owner::flight, "geodetic origin, for image generators"},
    Entry{"density_altitude_ft", Owner::flight, "air density of this ISA altitude"},
    Entry{"wind_from_deg", Owner::flight, "direction the flight's steady wind blows from, deg true"},
    Entry{"wind_speed_kt", Owner::both, "steady wind speed"},
    Entry{"density_kgpm3", Owner::cfd, "the CFD's air density"},
    Entry{"kinematic_viscosity_m2ps", Owner::cfd, "the CFD's kinematic viscosity"},
    Entry{"wind_over_deck_deg", Owner::cfd, "direction of the CFD's far-field wind from the bow (CFD x)"},
};

namespace detail {
template <std::size_t N>
consteval bool unique(const std::array<Entry, N>& table) {
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = i + 1; j < N; ++j)
      if (table[i].name == table[j].name) return false;
  return true;
}
template <std::size_t N>
consteval std::string_view find(const std::array<Entry, N>& table, std::string_view name) {
  for (const Entry& e : table)
    if (e.name == name) return e.name;
  // Reached only for a name missing from the table: not a constant expression, so it does not compile.
  throw "not in the scenario tables of pilcfd/common/scenario_sections.hpp";
}
}  // namespace detail

static_assert(detail::unique(k_sections) && detail::unique(k_environment_keys));

// A top-level entry of a scenario file, by name (compile-time checked).
consteval std::string_view section(std::string_view name) { return detail::find(k_sections, name); }
// A key of [environment], by name (compile-time checked).
consteval std::string_view environment_key(std::string_view name) { return detail::find(k_environment_keys, name); }

// Marks what `reader` (Owner::flight or Owner::cfd) does not read as used:
// the other side's sections and, in [environment], its keys. Call it on the
// root before reading, so that finish() refuses only what neither side reads.
void leave_to_other_reader(const config::Table& root, Owner reader);

}  // namespace pilcfd::scenario_file
