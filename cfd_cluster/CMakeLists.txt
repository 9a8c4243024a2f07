# CFD cluster: the solver libraries and the pilcfd-cfd-solver executable.
#   grid/      stretched tensor-product axes, rank blocks
#   numerics/  fields, Poisson multigrid, the Navier-Stokes step (no MPI)
#   geometry/  cell blocking from primitives
#   sources/   actuator-disk sources, cell search, deposition, sampling
#   parallel/  MPI decomposition and halo exchange, hypre cross-check
#   io/        checkpoint, VTK, slices, HDF5 airwake database
#   app/       scenario parsing, the solver's time loop, the executable
# The bridge (bridge/) comes with the coupling issue.

add_library(pilcfd_cfd_core STATIC
  grid/axis.cpp grid/block.cpp
  numerics/comm.cpp numerics/poisson_mg.cpp numerics/flow_solver.cpp
  geometry/primitives.cpp
  sources/disk.cpp sources/locator.cpp sources/deposit.cpp sources/sampler.cpp)
add_library(pilcfd::cfd_core ALIAS pilcfd_cfd_core)
target_include_directories(pilcfd_cfd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pilcfd_cfd_core PUBLIC pilcfd::common PRIVATE nanoflann::nanoflann pilcfd_warnings)
target_compile_options(pilcfd_cfd_core PRIVATE $<$<CONFIG:Release>:-O3 -march=native>)

