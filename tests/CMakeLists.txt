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
add_subdirectory(mpi)
foreach(component NET:net NET:monitor CFD:cfd_cluster COCKPIT:cockpit_bridge)
  string(REPLACE ":" ";" pair ${component})
  list(GET pair 0 option)
  list(GET pair 1 dir)
  if(PILCFD_ENABLE_${option} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(PILCFD_ENABLE_SIM)
  add_subdirectory(sim_server)
endif()
# Reference outputs of the whole product (needs every component).
if(PILCFD_ENABLE_NET AND PILCFD_ENABLE_SIM AND PILCFD_ENABLE_CFD AND PILCFD_ENABLE_COCKPIT)
  add_subdirectory(regression)
endif()
