# CFD tests. Unit tests use the numerics on one block (SerialComm, no MPI);
# functional tests run the MPI layer on 1 and 2 ranks through mpiexec.
set(CFD_TEST_DEFS PILCFD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

pilcfd_add_gtest(NAME test_cfd_grid SOURCES grid_test.cpp LIBS pilcfd::cfd_core LABELS unit)
target_compile_definitions(test_cfd_grid PRIVATE ${CFD_TEST_DEFS})
pilcfd_add_gtest(NAME test_cfd_numerics SOURCES poisson_test.cpp flow_test.cpp sources_test.cpp
                 LIBS pilcfd::cfd_core LABELS unit TIMEOUT 300)
target_include_directories(test_cfd_numerics PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(test_cfd_numerics PRIVATE $<$<CONFIG:Release>:-O3>)
