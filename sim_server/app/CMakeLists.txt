# pilcfd-sim: thin executable over pilcfd_fdm (subcommands trim, linearize,
# bench; a later `run` adds one entry to the table in main.cpp).
add_executable(pilcfd-sim main.cpp commands.cpp)
target_link_libraries(pilcfd-sim PRIVATE pilcfd::fdm nlohmann_json::nlohmann_json CLI11::CLI11 pilcfd_warnings)
