# pilcfd-sim: a thin executable over the flight libraries (subcommands trim,
# linearize, bench and run; the table is in main.cpp).
add_executable(pilcfd-sim main.cpp commands.cpp run_command.cpp flight_node.cpp sim_links.cpp plots.cpp)
target_link_libraries(pilcfd-sim PRIVATE pilcfd::fdm pilcfd::executive pilcfd::output pilcfd::coupling pilcfd::net
  pilcfd::common nlohmann_json::nlohmann_json CLI11::CLI11 pilcfd_warnings)
# The plotting script lies where pilcfd-sim looks for it (plots.hpp):
# <bin>/../share/pilcfd/ when installed, and the same place relative to the
# executable in the build tree (copied at configure time, again whenever the
# script changes).
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/../tools/plot_runs.py
  ${CMAKE_CURRENT_BINARY_DIR}/../share/pilcfd/plot_runs.py COPYONLY)
install(TARGETS pilcfd-sim)
install(PROGRAMS ${CMAKE_CURRENT_SOURCE_DIR}/../tools/plot_runs.py DESTINATION share/pilcfd)
