add_executable(pilcfd-net-bench net_bench.cpp)
target_link_libraries(pilcfd-net-bench PRIVATE pilcfd::net pilcfd::common CLI11::CLI11 nlohmann_json::nlohmann_json pilcfd_warnings)
install(TARGETS pilcfd-net-bench)
