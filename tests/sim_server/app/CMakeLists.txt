# pilcfd-sim as users, scripts and other processes see it (sim_server/app):
# its command line (regression), the piloted node and its pacing seen from
# another process over DDS (functional).
pilcfd_add_gtest(NAME test_sim_cli
  SOURCES cli_test.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS regression TIMEOUT 300)
target_compile_definitions(test_sim_cli PRIVATE ${PILCFD_SIM_TEST_DEFS}
  PILCFD_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios"
  PILCFD_PITCH_BUDGET_EXE="$<TARGET_FILE:pilcfd-pitch-budget>")
add_dependencies(test_sim_cli pilcfd-sim pilcfd-pitch-budget)

pilcfd_add_gtest(NAME test_piloted_node SOURCES piloted_test.cpp LIBS pilcfd::net nlohmann_json::nlohmann_json
  LABELS functional TIMEOUT 120)
target_compile_definitions(test_piloted_node PRIVATE
  PILCFD_SIM="$<TARGET_FILE:pilcfd-sim>" PILCFD_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_piloted_node pilcfd-sim)

# Pacing seen from outside the simulator: the loose-bound test and the
# benchmark tool (bench/sim_pacing.sh) share pacing_probe.hpp.
pilcfd_add_gtest(NAME test_sim_pacing SOURCES pacing_test.cpp LIBS pilcfd::net LABELS functional TIMEOUT 180)
target_compile_definitions(test_sim_pacing PRIVATE
  PILCFD_SIM="$<TARGET_FILE:pilcfd-sim>" PILCFD_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_sim_pacing pilcfd-sim)
add_executable(pilcfd-pacing-probe pacing_probe_main.cpp)
target_link_libraries(pilcfd-pacing-probe PRIVATE pilcfd::net pilcfd_warnings)

# The run folder's contract seen from outside (docs/run-folder.md): earlier
# runs refused, names, SIGINT / SIGTERM by PID, a full disk (a small tmpfs,
# skipped where it cannot be mounted), failed plots.
pilcfd_add_gtest(NAME test_sim_run_folder SOURCES run_folder_test.cpp LIBS nlohmann_json::nlohmann_json
  LABELS regression TIMEOUT 300)
target_compile_definitions(test_sim_run_folder PRIVATE
  PILCFD_SIM="$<TARGET_FILE:pilcfd-sim>" PILCFD_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_sim_run_folder pilcfd-sim)
