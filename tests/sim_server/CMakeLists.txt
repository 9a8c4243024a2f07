# Flight-model tests (mirror sim_server/). Unit tests need only the library
# and the committed data/uh60a tables; the trim sweep and the command-line
# checks are regression tests.
set(PILCFD_FDM_TEST_DEFS
  PILCFD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PILCFD_SIM_EXE="$<TARGET_FILE:pilcfd-sim>")

pilcfd_add_gtest(NAME test_fdm_unit
  SOURCES fdm/frames_test.cpp fdm/tables_test.cpp fdm/inflow_test.cpp fdm/rotor_test.cpp
          fdm/components_test.cpp fdm/config_test.cpp
  LIBS pilcfd::fdm pilcfd::common
  LABELS unit TIMEOUT 120)
target_compile_definitions(test_fdm_unit PRIVATE ${PILCFD_FDM_TEST_DEFS})

pilcfd_add_gtest(NAME test_fdm_trim
  SOURCES fdm/trim_test.cpp
  LIBS pilcfd::fdm pilcfd::common nlohmann_json::nlohmann_json
  LABELS regression TIMEOUT 300)
target_compile_definitions(test_fdm_trim PRIVATE ${PILCFD_FDM_TEST_DEFS})

pilcfd_add_gtest(NAME test_sim_cli
  SOURCES app/cli_test.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS regression TIMEOUT 300)
target_compile_definitions(test_sim_cli PRIVATE ${PILCFD_FDM_TEST_DEFS})
add_dependencies(test_sim_cli pilcfd-sim)
add_subdirectory(launcher)
