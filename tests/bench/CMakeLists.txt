# The soak bench (bench/soak.sh, bench/soak_sample.py): the sampler and its
# bounds on synthetic processes of known figures (unit: no DDS), and a short
# soak of each real topology (coupled lockstep 30 s, piloted realtime 20 s).
set(soak_test ${CMAKE_CURRENT_SOURCE_DIR}/test_soak.py)
add_test(NAME bench.soak_sampler COMMAND /usr/bin/python3 ${soak_test} sampler ${PROJECT_SOURCE_DIR})
set_tests_properties(bench.soak_sampler PROPERTIES LABELS unit TIMEOUT 120)
foreach(kind coupled piloted)
  add_test(NAME bench.soak_${kind}_smoke
    COMMAND /usr/bin/python3 ${soak_test} ${kind} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(bench.soak_${kind}_smoke PROPERTIES LABELS functional TIMEOUT 300)
endforeach()
