# The main of the MPI test binaries (mpi_gtest_main.cpp), which run through
# mpiexec; the tests themselves sit beside the code they test
# (tests/cfd_cluster/mpmd/, run/, and the deposition's).
add_library(pilcfd_mpi_gtest_main STATIC mpi_gtest_main.cpp)
target_link_libraries(pilcfd_mpi_gtest_main PUBLIC GTest::gtest MPI::MPI_CXX PRIVATE pilcfd_warnings)
