pilcfd_add_gtest(NAME test_monitor_unit SOURCES metrics_test.cpp slice_test.cpp
  LIBS pilcfd::monitor PNG::PNG LABELS unit)

# Over DDS on loopback: the monitor and the scripted load as separate processes.
pilcfd_add_gtest(NAME test_monitor_functional SOURCES functional_test.cpp
  LIBS Boost::headers nlohmann_json::nlohmann_json Threads::Threads LABELS functional TIMEOUT 300)
target_compile_definitions(test_monitor_functional PRIVATE
  PILCFD_MONITOR_EXE="$<TARGET_FILE:pilcfd-monitor>" PILCFD_MONITOR_LOAD_EXE="$<TARGET_FILE:pilcfd-monitor-load>")
add_dependencies(test_monitor_functional pilcfd-monitor pilcfd-monitor-load)

# The dashboard in headless Chromium; the screenshot stays in this build folder.
pilcfd_add_gtest(NAME test_monitor_dashboard SOURCES dashboard_test.cpp
  LIBS Boost::headers nlohmann_json::nlohmann_json Threads::Threads PNG::PNG LABELS functional TIMEOUT 400)
target_compile_definitions(test_monitor_dashboard PRIVATE
  PILCFD_MONITOR_EXE="$<TARGET_FILE:pilcfd-monitor>" PILCFD_MONITOR_LOAD_EXE="$<TARGET_FILE:pilcfd-monitor-load>"
  PILCFD_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(test_monitor_dashboard pilcfd-monitor pilcfd-monitor-load)
