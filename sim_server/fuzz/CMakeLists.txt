# Fuzz target of the scenario file (cmake/PilcfdFuzz.cmake, docs/cockpit.md
# "Fuzzing"); seeds: scenarios of each kind (flight, trim sweep, piloted,
# coupled with [cfd] sections).
pilcfd_add_fuzz_target(NAME pilcfd_scenario_fuzz SOURCES scenario_fuzz.cpp LIBS pilcfd::scenario
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds MUTATIONS 3000)
