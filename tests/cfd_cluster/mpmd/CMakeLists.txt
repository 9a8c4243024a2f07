# The MPMD pattern of the coupled job (cfd_cluster/mpmd/), 1 + 2 processes
# with their own main (tests/mpi/mpi_gtest_main.cpp), run through mpiexec.
add_executable(test_mpi_mpmd mpmd_test.cpp)
target_link_libraries(test_mpi_mpmd PRIVATE pilcfd::cfd_mpmd pilcfd_mpi_gtest_main pilcfd_warnings)
# As root (CI), Open MPI needs explicit permission; 3 processes on 2 cores need --oversubscribe.
add_test(NAME mpi.mpmd_bridge_pattern
  COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
          -n 1 $<TARGET_FILE:test_mpi_mpmd> : -n 2 $<TARGET_FILE:test_mpi_mpmd>)
# Leak checking is off for MPI processes under the asan preset: Open MPI's
# plugins are unloaded at MPI_Finalize and leave unattributable allocations.
set_tests_properties(mpi.mpmd_bridge_pattern PROPERTIES LABELS functional TIMEOUT 120
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;ASAN_OPTIONS=detect_leaks=0")
