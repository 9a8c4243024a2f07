# The CI run of every fuzz target (cmake/PilcfdFuzz.cmake): its replay
# driver over the checked-in seeds and a fixed number of deterministic
# mutations, under ASan + UBSan. A crash, a sanitizer report or a violated
# invariant (the target aborts) fails the test.
get_property(replays GLOBAL PROPERTY PILCFD_FUZZ_REPLAYS)
foreach(r IN LISTS replays)
  string(REPLACE "|" ";" parts "${r}")
  list(GET parts 0 name)
  list(GET parts 1 seeds)
  list(GET parts 2 mutations)
  add_test(NAME fuzz_replay.${name} COMMAND ${name}_replay --mutations ${mutations} ${seeds})
  set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS unit TIMEOUT 120
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endforeach()
