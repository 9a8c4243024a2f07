# The scenario reader and the reference trajectory (sim_server/scenario).
pilcfd_add_gtest(NAME test_scenario SOURCES scenario_test.cpp LIBS pilcfd::scenario LABELS unit)
target_compile_definitions(test_scenario PRIVATE PILCFD_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")
