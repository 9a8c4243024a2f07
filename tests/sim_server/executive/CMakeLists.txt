# The flight executive (sim_server/executive): its observers and checks
# alone (unit), then whole flights through pilcfd-sim run, asserted on the
# summary.json and timeseries.csv they write (regression).
pilcfd_add_gtest(NAME test_executive_unit SOURCES checks_test.cpp LIBS pilcfd::executive LABELS unit TIMEOUT 120)
target_compile_definitions(test_executive_unit PRIVATE PILCFD_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")

pilcfd_add_gtest(NAME test_scenario_runs SOURCES run_regression_test.cpp LIBS nlohmann_json::nlohmann_json pilcfd::common
  LABELS regression TIMEOUT 300)
target_compile_definitions(test_scenario_runs PRIVATE
  PILCFD_SIM="$<TARGET_FILE:pilcfd-sim>" PILCFD_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_scenario_runs pilcfd-sim)
