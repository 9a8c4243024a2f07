cmake_minimum_required(VERSION 3.25)
# idlc emits C, so C is a project language alongside C++.
project(pilcfd VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Components can be switched off to build one part alone (a developer working
# on the flight model does not need MPI or DDS configured). All default ON.
option(PILCFD_ENABLE_NET "DDS message layer, monitor and node programs" ON)
option(PILCFD_ENABLE_SIM "Flight model, controller and pilcfd-sim" ON)
option(PILCFD_ENABLE_CFD "CFD solver and bridge" ON)
option(PILCFD_ENABLE_COCKPIT "Cockpit / image-generator bridge" ON)
option(PILCFD_BUILD_TESTS "Build the GoogleTest suites" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PilcfdDependencies)
include(PilcfdWarnings)
include(PilcfdLayering)
include(PilcfdFuzz)

add_subdirectory(common)
add_subdirectory(deploy/lab/linkem)
if(PILCFD_ENABLE_NET)
  add_subdirectory(idl)
  add_subdirectory(net)
  add_subdirectory(monitor)
endif()
if(PILCFD_ENABLE_SIM)
  add_subdirectory(sim_server)
endif()
if(PILCFD_ENABLE_CFD)
  add_subdirectory(cfd_cluster)
endif()
if(PILCFD_ENABLE_COCKPIT)
  add_subdirectory(cockpit_bridge)
endif()
# The launcher needs both halves (it starts and checks them).
if(PILCFD_ENABLE_SIM AND PILCFD_ENABLE_CFD AND PILCFD_ENABLE_NET)
  add_subdirectory(sim_server/launcher)
endif()

# Every folder keeps the rule docs/architecture.md gives it (checked at build time).
pilcfd_enforce_layering()

if(PILCFD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
