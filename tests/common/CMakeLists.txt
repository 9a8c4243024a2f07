pilcfd_add_gtest(NAME test_common_config SOURCES config_test.cpp LIBS pilcfd::common LABELS unit)
pilcfd_add_gtest(NAME test_common_runtime SOURCES runtime_helpers_test.cpp LIBS pilcfd::common CLI11::CLI11 LABELS unit)
pilcfd_add_gtest(NAME test_common_scenario_sections SOURCES scenario_sections_test.cpp LIBS pilcfd::common LABELS unit)
target_compile_definitions(test_common_scenario_sections PRIVATE PILCFD_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")
