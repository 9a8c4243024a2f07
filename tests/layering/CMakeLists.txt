# The build-time layering check (cmake/check_layering.cmake) refuses what its
# rules forbid and passes what they allow: each case is a one-file manifest.
set(layering_script ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
function(pilcfd_layering_case name rule file)
  set(manifest ${CMAKE_CURRENT_BINARY_DIR}/${name}.manifest)
  file(WRITE ${manifest} "${rule}|${CMAKE_CURRENT_SOURCE_DIR}/${file}\n")
  # The shell prints the check's exit status after its output, so one
  # expression asserts both the message and the failure (or the success).
  add_test(NAME layering.${name} COMMAND sh -c "${CMAKE_COMMAND} -DMANIFEST=${manifest} -P ${layering_script} 2>&1; echo \"exit status $?\"")
  set_tests_properties(layering.${name} PROPERTIES LABELS unit ${ARGN})
endfunction()
pilcfd_layering_case(plain_refuses_dds plain dds_in_fdm.cpp
  PASS_REGULAR_EXPRESSION "dds_in_fdm.cpp:4: a 'plain' folder may not use dds.*exit status [1-9]")
pilcfd_layering_case(plain_refuses_wall_clock plain clock_in_numerics.cpp
  PASS_REGULAR_EXPRESSION "clock_in_numerics.cpp:5: a 'plain' folder may not use clock.*exit status [1-9]")
pilcfd_layering_case(hdf5_reader_may_not_use_dds plain_hdf5 dds_in_fdm.cpp
  PASS_REGULAR_EXPRESSION "may not use dds.*exit status [1-9]")
pilcfd_layering_case(cluster_library_may_not_use_dds no_dds dds_in_fdm.cpp
  PASS_REGULAR_EXPRESSION "may not use dds.*exit status [1-9]")
pilcfd_layering_case(plain_accepts_clean_code plain clean_plain.cpp PASS_REGULAR_EXPRESSION "exit status 0")
