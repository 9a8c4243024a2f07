pilcfd_add_gtest(NAME test_common_config SOURCES config_test.cpp LIBS pilcfd::common LABELS unit)
pilcfd_add_gtest(NAME test_common_runtime SOURCES runtime_helpers_test.cpp LIBS pilcfd::common LABELS unit)
