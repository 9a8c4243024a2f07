# The namespace lab (deploy/lab/): the coupled smoke scenario flown across
# five network namespaces with `pilcfd run --hosts` (deploy/lab/run-lab.sh)
# and compared with the loopback run; runs stopped mid-way. Functional,
# needs root (skipped otherwise); about 2-3 minutes of runs on the loaded
# 2-core machine (docs/deploy.md, "Lab layout").
pilcfd_add_gtest(NAME test_namespace_lab SOURCES namespace_lab_test.cpp
  LIBS nlohmann_json::nlohmann_json LABELS functional TIMEOUT 300)
target_compile_definitions(test_namespace_lab PRIVATE PILCFD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PILCFD_LAUNCHER="$<TARGET_FILE:pilcfd>")
add_dependencies(test_namespace_lab pilcfd)
