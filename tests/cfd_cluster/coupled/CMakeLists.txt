# The solver ranks' side of the coupled loop (cfd_cluster/coupled/): the
# coupled case's start-up checks and the search thread (unit), and the
# coupled loop end to end.
pilcfd_add_gtest(NAME test_cfd_coupled_config SOURCES coupled_config_test.cpp LIBS pilcfd::cfd_config LABELS unit)
target_compile_definitions(test_cfd_coupled_config PRIVATE ${CFD_TEST_DEFS})
target_include_directories(test_cfd_coupled_config PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
pilcfd_add_gtest(NAME test_cfd_search_thread SOURCES search_thread_test.cpp LIBS pilcfd::cfd_coupled LABELS unit)

# The coupled loop end to end: pilcfd-coupling-bench (the stand-in flight
# model) against the MPMD job, bridge + 2 solver ranks; and a killed rank.
if(PILCFD_ENABLE_NET)
  pilcfd_add_gtest(NAME test_cfd_coupled SOURCES coupled_test.cpp LIBS nlohmann_json::nlohmann_json
                   LABELS functional TIMEOUT 240)
  target_compile_definitions(test_cfd_coupled PRIVATE PILCFD_TEST_CASES="${PROJECT_SOURCE_DIR}/scenarios/test"
    PILCFD_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}" MPIEXEC="${MPIEXEC_EXECUTABLE}"
    PILCFD_BENCH_EXE="$<TARGET_FILE:pilcfd-coupling-bench>" PILCFD_SOLVER_EXE="$<TARGET_FILE:pilcfd-cfd-solver>")
  add_dependencies(test_cfd_coupled pilcfd-coupling-bench pilcfd-cfd-bridge pilcfd-cfd-solver)
endif()
