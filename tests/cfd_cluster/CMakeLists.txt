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
target_compile_definitions(test_cfd_mpi PRIVATE PILCFD_TEST_CASES="${CMAKE_CURRENT_SOURCE_DIR}/cases")
add_test(NAME cfd.mpi_two_ranks
  COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n 2 $<TARGET_FILE:test_cfd_mpi>)
set_tests_properties(cfd.mpi_two_ranks PROPERTIES LABELS functional TIMEOUT 300
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;ASAN_OPTIONS=detect_leaks=0")
