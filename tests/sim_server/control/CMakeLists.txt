pilcfd_add_gtest(NAME test_control_nldi SOURCES nldi_test.cpp LIBS pilcfd::control LABELS unit)
