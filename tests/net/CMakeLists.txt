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
