# CFD cluster: the solver libraries and the pilcfd-cfd-solver executable.
#   grid/      stretched tensor-product axes, rank blocks
#   numerics/  fields, Poisson multigrid, the Navier-Stokes step (no MPI)
#   geometry/  cell blocking from primitives
#   sources/   actuator-disk sources, cell search, deposition, sampling
#   parallel/  MPI decomposition and halo exchange, hypre cross-check
#   io/        checkpoint, VTK, slices, HDF5 airwake database
#   config/    the CFD half of a scenario file (case reader, no MPI, hypre or HDF5)
#   app/       the solver's time loop, the executable
#   bridge/    the coupled loop: the exchange (plain), the solver ranks' side
#              and the bridge's (MPI), the bridge's DDS node, the coupling bench

add_library(pilcfd_cfd_core STATIC
  grid/axis.cpp grid/block.cpp
  numerics/comm.cpp numerics/poisson_mg.cpp numerics/flow_solver.cpp
  geometry/primitives.cpp
  sources/disk.cpp sources/text_fields.cpp sources/locator.cpp sources/deposit.cpp sources/sampler.cpp)
add_library(pilcfd::cfd_core ALIAS pilcfd_cfd_core)
target_include_directories(pilcfd_cfd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pilcfd_cfd_core PUBLIC pilcfd::common PRIVATE Eigen3::Eigen nanoflann::nanoflann pilcfd_warnings)
target_compile_options(pilcfd_cfd_core PRIVATE $<$<CONFIG:Release>:-O3 -march=native>)
# The solver's velocity precision (numerics/flow_solver.hpp): float unless
# this is set; the validation builds a double copy to compare against.
option(PILCFD_CFD_VELOCITY_DOUBLE "CFD velocity in double precision (validation comparison build)" OFF)
if(PILCFD_CFD_VELOCITY_DOUBLE)
  target_compile_definitions(pilcfd_cfd_core PUBLIC PILCFD_CFD_VELOCITY_DOUBLE)
endif()

add_library(pilcfd_cfd_parallel STATIC parallel/mpi_comm.cpp parallel/hypre_poisson.cpp)
add_library(pilcfd::cfd_parallel ALIAS pilcfd_cfd_parallel)
target_link_libraries(pilcfd_cfd_parallel PUBLIC pilcfd_cfd_core MPI::MPI_CXX HYPRE::HYPRE PRIVATE pilcfd_warnings)

add_library(pilcfd_cfd_io STATIC io/checkpoint.cpp io/vtk.cpp io/slices.cpp io/airwake_hdf5.cpp)
add_library(pilcfd::cfd_io ALIAS pilcfd_cfd_io)
target_link_libraries(pilcfd_cfd_io PUBLIC pilcfd_cfd_parallel PRIVATE HDF5::HDF5 pilcfd_warnings)

# The case reader: what the launcher links to check a scenario's CFD half,
# so it depends only on common/ and the plain solver library (the types it
# fills, the grid axes, the primitives' and the disk's checks), not on MPI,
# hypre or HDF5.
add_library(pilcfd_cfd_config STATIC config/case_config.cpp)
add_library(pilcfd::cfd_config ALIAS pilcfd_cfd_config)
target_link_libraries(pilcfd_cfd_config PUBLIC pilcfd_cfd_core pilcfd::common PRIVATE pilcfd_warnings)

add_library(pilcfd_cfd_app STATIC app/solver_run.cpp)
add_library(pilcfd::cfd_app ALIAS pilcfd_cfd_app)
target_link_libraries(pilcfd_cfd_app PUBLIC pilcfd_cfd_config pilcfd_cfd_io nlohmann_json::nlohmann_json PRIVATE pilcfd_warnings)

# The exchange without DDS or MPI, and the solver ranks' side of the loop.
add_library(pilcfd_cfd_coupling STATIC bridge/exchange.cpp bridge/search_thread.cpp bridge/links.cpp
  bridge/mpmd.cpp bridge/coupled_solver.cpp)
add_library(pilcfd::cfd_coupling ALIAS pilcfd_cfd_coupling)
target_link_libraries(pilcfd_cfd_coupling PUBLIC pilcfd_cfd_app Threads::Threads PRIVATE pilcfd_warnings)

add_executable(pilcfd-cfd-solver app/main.cpp)
target_link_libraries(pilcfd-cfd-solver PRIVATE pilcfd_cfd_coupling CLI11::CLI11 pilcfd_warnings)

# The bridge (the cluster's DDS participant) and the coupling bench (a DDS
# stand-in for the flight model; the coupling study).
if(PILCFD_ENABLE_NET)
  add_library(pilcfd_cfd_bridge STATIC bridge/bridge_node.cpp)
  target_link_libraries(pilcfd_cfd_bridge PUBLIC pilcfd_cfd_coupling pilcfd::net PRIVATE pilcfd_warnings)
  add_executable(pilcfd-cfd-bridge bridge/main.cpp)
  target_link_libraries(pilcfd-cfd-bridge PRIVATE pilcfd_cfd_bridge CLI11::CLI11 pilcfd_warnings)

  add_library(pilcfd_cfd_bench STATIC bridge/standin.cpp bridge/job.cpp bridge/bench.cpp)
  target_link_libraries(pilcfd_cfd_bench PUBLIC pilcfd_cfd_app pilcfd_cfd_coupling pilcfd::net PRIVATE pilcfd_warnings)
  add_executable(pilcfd-coupling-bench bridge/coupling_bench.cpp)
  target_link_libraries(pilcfd-coupling-bench PRIVATE pilcfd_cfd_bench CLI11::CLI11 pilcfd_warnings)
  target_compile_definitions(pilcfd-coupling-bench PRIVATE PILCFD_MPIEXEC="${MPIEXEC_EXECUTABLE}"
    PILCFD_SOLVER_EXE="$<TARGET_FILE:pilcfd-cfd-solver>" PILCFD_BRIDGE_EXE="$<TARGET_FILE:pilcfd-cfd-bridge>")
endif()
