pilcfd_add_gtest(NAME test_common_config SOURCES config_test.cpp LIBS pilcfd::common LABELS unit)
