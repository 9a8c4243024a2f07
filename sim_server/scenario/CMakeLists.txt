# The flight side of the scenario files and the reference trajectory: a
# plain library, no DDS or clock. It checks a scenario's pace with the
# executive's parser (pilcfd::pace, which depends on nothing).
add_library(pilcfd_scenario STATIC scenario.cpp trajectory.cpp)
add_library(pilcfd::scenario ALIAS pilcfd_scenario)
target_include_directories(pilcfd_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pilcfd_scenario PUBLIC pilcfd::pace pilcfd::control pilcfd::common
  nlohmann_json::nlohmann_json PRIVATE pilcfd_warnings)
