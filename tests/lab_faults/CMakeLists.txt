# The lab's link emulator (deploy/lab/linkem/): its impairment model alone
# (unit), and the emulator carrying a host's link in a namespace lab,
# measured with a UDP echo; two faults of deploy/lab/fault-bench.sh (a link
# cut and restored, the cockpit killed) checked in the lab (functional;
# both need root for network namespaces, skipped where they are not
# permitted).
pilcfd_add_gtest(NAME test_linkem_model SOURCES impairment_test.cpp LIBS pilcfd_linkem_model LABELS unit)
add_executable(pilcfd-lab-echo lab_echo.cpp)
target_link_libraries(pilcfd-lab-echo PRIVATE pilcfd_warnings)
pilcfd_add_gtest(NAME test_lab_link SOURCES lab_link_test.cpp LIBS nlohmann_json::nlohmann_json LABELS functional
  TIMEOUT 180)
target_compile_definitions(test_lab_link PRIVATE PILCFD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PILCFD_LINKEM_EXE="$<TARGET_FILE:pilcfd-linkem>" PILCFD_LAB_ECHO_EXE="$<TARGET_FILE:pilcfd-lab-echo>")
add_dependencies(test_lab_link pilcfd-linkem pilcfd-lab-echo)
if(TARGET pilcfd-sim AND TARGET pilcfd-cfd-bridge AND TARGET pilcfd-cockpit AND TARGET pilcfd-monitor)
  add_test(NAME lab_faults.cut_and_cockpit
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_lab_faults.py ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(lab_faults.cut_and_cockpit PROPERTIES LABELS functional TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
