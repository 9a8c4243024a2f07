# Reference outputs (regression tier): lockstep runs of the product compared
# bit for bit, outside wall-time figures, with tests/regression/reference/.
pilcfd_add_gtest(NAME test_reference_outputs SOURCES reference_outputs_test.cpp
  LIBS pilcfd::net nlohmann_json::nlohmann_json HDF5::HDF5 LABELS regression TIMEOUT 300)
target_compile_definitions(test_reference_outputs PRIVATE
  PILCFD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MPIEXEC="${MPIEXEC_EXECUTABLE}"
  PILCFD_SIM_EXE="$<TARGET_FILE:pilcfd-sim>" PILCFD_LAUNCHER_EXE="$<TARGET_FILE:pilcfd>"
  PILCFD_SOLVER_EXE="$<TARGET_FILE:pilcfd-cfd-solver>" PILCFD_COCKPIT_EXE="$<TARGET_FILE:pilcfd-cockpit>")
add_dependencies(test_reference_outputs pilcfd-sim pilcfd pilcfd-cfd-solver pilcfd-cfd-bridge pilcfd-cockpit)
