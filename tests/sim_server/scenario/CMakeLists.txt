pilcfd_add_gtest(NAME test_scenario SOURCES scenario_test.cpp LIBS pilcfd::scenario LABELS unit)
target_compile_definitions(test_scenario PRIVATE PILCFD_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")

pilcfd_add_gtest(NAME test_scenario_runs SOURCES run_regression_test.cpp LIBS nlohmann_json::nlohmann_json
  LABELS regression TIMEOUT 300)
target_compile_definitions(test_scenario_runs PRIVATE
  PILCFD_SIM="$<TARGET_FILE:pilcfd-sim>" PILCFD_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_scenario_runs pilcfd-sim)

pilcfd_add_gtest(NAME test_piloted_node SOURCES piloted_test.cpp LIBS pilcfd::net LABELS functional TIMEOUT 120)
target_compile_definitions(test_piloted_node PRIVATE
  PILCFD_SIM="$<TARGET_FILE:pilcfd-sim>" PILCFD_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_piloted_node pilcfd-sim)
