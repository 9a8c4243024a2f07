# CFD tests. Unit tests use the numerics on one block (SerialComm, no MPI);
# functional tests run the MPI layer on 1 and 2 ranks through mpiexec.
set(CFD_TEST_DEFS PILCFD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

pilcfd_add_gtest(NAME test_cfd_grid SOURCES grid_test.cpp LIBS pilcfd::cfd_core LABELS unit)
target_compile_definitions(test_cfd_grid PRIVATE ${CFD_TEST_DEFS})
pilcfd_add_gtest(NAME test_cfd_numerics SOURCES poisson_test.cpp flow_test.cpp sources_test.cpp
                 LIBS pilcfd::cfd_core LABELS unit TIMEOUT 300)
target_include_directories(test_cfd_numerics PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(test_cfd_numerics PRIVATE $<$<CONFIG:Release>:-O3>)

# 2-rank functional tests (MPI main from tests/mpi).
add_executable(test_cfd_mpi mpi_test.cpp)
target_link_libraries(test_cfd_mpi PRIVATE pilcfd::cfd_app pilcfd_mpi_gtest_main pilcfd_warnings)
target_compile_definitions(test_cfd_mpi PRIVATE PILCFD_TEST_CASES="${PROJECT_SOURCE_DIR}/scenarios/test")
add_test(NAME cfd.mpi_two_ranks
  COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n 2 $<TARGET_FILE:test_cfd_mpi>)
set_tests_properties(cfd.mpi_two_ranks PROPERTIES LABELS functional TIMEOUT 300
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;ASAN_OPTIONS=detect_leaks=0")

pilcfd_add_gtest(NAME test_cfd_config SOURCES config_test.cpp LIBS pilcfd::cfd_config LABELS unit)
target_compile_definitions(test_cfd_config PRIVATE ${CFD_TEST_DEFS})

# The executable on the smoke scenario, 2 ranks (writes slices, VTK,
# checkpoint and the HDF5 airwake into the build tree), and a refusal.
add_test(NAME cfd.solver_smoke_2ranks
  COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n 2 $<TARGET_FILE:pilcfd-cfd-solver>
          --case ${PROJECT_SOURCE_DIR}/scenarios/bench_hover_4ft_smoke.toml --json --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_run)
set_tests_properties(cfd.solver_smoke_2ranks PROPERTIES LABELS regression TIMEOUT 120
  PASS_REGULAR_EXPRESSION "\"disk_velocity_over_vh\""
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;ASAN_OPTIONS=detect_leaks=0")
add_test(NAME cfd.solver_refuses_bad_case
  COMMAND $<TARGET_FILE:pilcfd-cfd-solver> --case ${CMAKE_CURRENT_SOURCE_DIR}/cases/bad_unknown_key.toml)
set_tests_properties(cfd.solver_refuses_bad_case PROPERTIES LABELS functional TIMEOUT 60
  PASS_REGULAR_EXPRESSION "refused: .*cfd.numerics.dt_seconds")

# The source-point file reader and the case that names such a file.
pilcfd_add_gtest(NAME test_cfd_source_file SOURCES source_file_test.cpp LIBS pilcfd::cfd_app LABELS unit)

# The search (three methods select the same cells) and the cloud-in-cell
# deposition (conservation, continuity, the momentum equation).
pilcfd_add_gtest(NAME test_cfd_search_deposit SOURCES search_test.cpp deposit_test.cpp
                 LIBS pilcfd::cfd_core LABELS unit)
target_include_directories(test_cfd_search_deposit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Cloud-in-cell deposition across a block interface, 2 ranks.
add_executable(test_cfd_deposit_mpi deposit_mpi_test.cpp)
target_link_libraries(test_cfd_deposit_mpi PRIVATE pilcfd::cfd_parallel pilcfd_mpi_gtest_main pilcfd_warnings)
add_test(NAME cfd.deposit_two_ranks
  COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n 2 $<TARGET_FILE:test_cfd_deposit_mpi>)
set_tests_properties(cfd.deposit_two_ranks PROPERTIES LABELS functional TIMEOUT 120
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;ASAN_OPTIONS=detect_leaks=0")

# The coupled loop's plain parts (the exchange, its checks and files, the
# cylinder, the search thread) and the coupled case's start-up checks.
pilcfd_add_gtest(NAME test_cfd_exchange SOURCES exchange_test.cpp coupled_config_test.cpp
                 LIBS pilcfd::cfd_coupling LABELS unit)
target_compile_definitions(test_cfd_exchange PRIVATE ${CFD_TEST_DEFS})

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
