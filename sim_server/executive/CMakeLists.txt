# pilcfd_pace: how a run is paced against the wall clock (a parser; no
# dependencies, so the scenario reader can check a scenario's pace).
add_library(pilcfd_pace STATIC pace.cpp)
add_library(pilcfd::pace ALIAS pilcfd_pace)
target_include_directories(pilcfd_pace PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pilcfd_pace PRIVATE pilcfd_warnings)
# pilcfd_executive: the uncoupled flight executive (set-up, controller,
# step, observers, checks) and the trim sweep: plain libraries over fdm and
# control, no DDS or clock.
add_library(pilcfd_executive STATIC flight_setup.cpp flight_controller.cpp flight_run.cpp observers.cpp checks.cpp
  trim_sweep.cpp)
add_library(pilcfd::executive ALIAS pilcfd_executive)
target_include_directories(pilcfd_executive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pilcfd_executive PUBLIC pilcfd::scenario pilcfd::pace pilcfd::fdm pilcfd::control pilcfd::common
  PRIVATE pilcfd_warnings)
