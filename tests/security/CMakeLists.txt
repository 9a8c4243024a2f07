# DDS Security across the namespace lab (deploy/lab/netns.sh, deploy/security/): the peers
# are sec_peer (net/) and the programs pilcfd-sim, pilcfd-monitor and pilcfd-cockpit. Needs root for the namespaces; skipped (77)
# where `ip netns` is not permitted.
add_executable(sec_peer sec_peer.cpp)
target_link_libraries(sec_peer PRIVATE pilcfd::net pilcfd_warnings)

add_test(NAME security.secure_lab
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/secure_lab_test.sh
    $<TARGET_FILE:pilcfd-sim> $<TARGET_FILE:sec_peer> ${PROJECT_SOURCE_DIR}
    $<TARGET_FILE:pilcfd-monitor> $<TARGET_FILE:pilcfd-cockpit>)
set_tests_properties(security.secure_lab PROPERTIES
  LABELS functional TIMEOUT 240 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

pilcfd_add_gtest(NAME test_security_config SOURCES security_config_test.cpp LIBS pilcfd::net LABELS functional)

# The grants as Cyclone enforces them, role by role, on loopback (no root needed).
add_test(NAME security.grants
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/grants_test.sh $<TARGET_FILE:sec_peer> ${PROJECT_SOURCE_DIR})
set_tests_properties(security.grants PROPERTIES LABELS functional TIMEOUT 120)
