pilcfd_add_gtest(NAME test_net_unit SOURCES unit_test.cpp LIBS pilcfd::net LABELS unit)
target_compile_definitions(test_net_unit PRIVATE
  PILCFD_LOOPBACK_XML_PATH="${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")

add_executable(net_peer net_peer.cpp)
target_link_libraries(net_peer PRIVATE pilcfd::net pilcfd_warnings)

pilcfd_add_gtest(NAME test_net_functional SOURCES functional_test.cpp LIBS pilcfd::net
  LABELS functional TIMEOUT 300)
target_compile_definitions(test_net_functional PRIVATE PILCFD_NET_PEER="$<TARGET_FILE:net_peer>"
  PILCFD_NET_BENCH="$<TARGET_FILE:pilcfd-net-bench>")
add_dependencies(test_net_functional net_peer pilcfd-net-bench)

pilcfd_add_gtest(NAME test_net_udp SOURCES udp_test.cpp LIBS pilcfd::udp LABELS functional)

# The interop profile with Fast DDS (skipped, with its reason, where
# pilcfd-fastdds-echo is not built).
pilcfd_add_gtest(NAME test_net_fastdds_interop SOURCES fastdds_interop_test.cpp
  LIBS pilcfd::net nlohmann_json::nlohmann_json LABELS functional TIMEOUT 180)
target_compile_definitions(test_net_fastdds_interop PRIVATE PILCFD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PILCFD_BUILD_DIR="${PROJECT_BINARY_DIR}" PILCFD_SIM="$<TARGET_FILE:pilcfd-sim>")
add_dependencies(test_net_fastdds_interop pilcfd-sim)
if(TARGET pilcfd-fastdds-echo)
  target_compile_definitions(test_net_fastdds_interop PRIVATE PILCFD_FASTDDS_ECHO="$<TARGET_FILE:pilcfd-fastdds-echo>")
  add_dependencies(test_net_fastdds_interop pilcfd-fastdds-echo)
endif()
