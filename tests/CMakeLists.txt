# Tests mirror the source tree. Three tiers, told apart by ctest labels:
#   unit        pure libraries: no DDS, MPI or sockets
#   functional  DDS on loopback, one or two MPI ranks, UDP on loopback
#   regression  short smoke runs compared with stored results
include(GoogleTest)

# pilcfd_add_gtest(NAME name SOURCES ... LIBS ... LABELS ... [TIMEOUT s])
function(pilcfd_add_gtest)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main pilcfd_warnings)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  gtest_discover_tests(${T_NAME}
    PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(common)
add_subdirectory(layering)
add_subdirectory(docs)
add_subdirectory(tools)
add_subdirectory(mpi)
add_subdirectory(fuzz)
add_subdirectory(lab_faults)
# One folder per component, added when the component is built.
if(PILCFD_ENABLE_NET)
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
# DDS Security in the namespace lab: the sim, the monitor, the cockpit and net/ peers.
if(PILCFD_ENABLE_NET AND PILCFD_ENABLE_SIM AND PILCFD_ENABLE_COCKPIT)
  add_subdirectory(security)
endif()
# Reference outputs of the whole product (needs every component).
if(PILCFD_ENABLE_NET AND PILCFD_ENABLE_SIM AND PILCFD_ENABLE_CFD AND PILCFD_ENABLE_COCKPIT)
  add_subdirectory(regression)
  # The soak bench's own tests (the whole topology again).
  add_subdirectory(bench)
endif()
# The namespace lab: the coupled topology across hosts (needs the launcher,
# the sim, the CFD and its bridge).
if(PILCFD_ENABLE_NET AND PILCFD_ENABLE_SIM AND PILCFD_ENABLE_CFD)
  add_subdirectory(lab)
endif()
