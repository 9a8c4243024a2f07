# Fuzz targets (docs/cockpit.md, "Fuzzing"). Each target is one source that
# defines LLVMFuzzerTestOneInput, plus a small seed corpus checked in beside it.
#
# - With -DPILCFD_FUZZ=ON under clang the target is a libFuzzer binary
#   (-fsanitize=fuzzer,address,undefined); configure that build with the
#   sanitizers in CMAKE_CXX_FLAGS as well (fuzzer-no-link,address,undefined)
#   so that the libraries it calls are instrumented too.
# - Otherwise (any compiler, g++ in CI) it is <name>_replay: the same source
#   linked with tests/fuzz/replay_main.cpp, a bounded deterministic driver
#   that feeds the seed corpus and a fixed number of mutations of it, built
#   with -fsanitize=address,undefined; tests/fuzz registers one ctest test
#   per target. The libraries it links are instrumented only in the asan
#   preset; in the other builds ASan still checks the target's own code and
#   every heap access through its interceptors (memcpy, strlen, new/delete).
option(PILCFD_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(PILCFD_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PILCFD_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()

# pilcfd_add_fuzz_target(NAME name SOURCES ... LIBS ... SEEDS dir [MUTATIONS n])
# MUTATIONS: inputs the CI replay derives from the seeds (default 3000).
function(pilcfd_add_fuzz_target)
  cmake_parse_arguments(F "" "NAME;SEEDS;MUTATIONS" "SOURCES;LIBS" ${ARGN})
  if(NOT F_MUTATIONS)
    set(F_MUTATIONS 3000)
  endif()
  if(NOT IS_DIRECTORY "${F_SEEDS}")
    message(FATAL_ERROR "pilcfd_add_fuzz_target(${F_NAME}): no seed folder ${F_SEEDS}")
  endif()
  if(PILCFD_FUZZ)
    add_executable(${F_NAME} ${F_SOURCES})
    target_link_libraries(${F_NAME} PRIVATE ${F_LIBS} pilcfd_warnings)
    target_include_directories(${F_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz)
    target_compile_options(${F_NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
  elseif(PILCFD_BUILD_TESTS)
    set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    add_executable(${F_NAME}_replay ${F_SOURCES} ${PROJECT_SOURCE_DIR}/tests/fuzz/replay_main.cpp)
    target_link_libraries(${F_NAME}_replay PRIVATE ${F_LIBS} pilcfd_warnings)
    target_include_directories(${F_NAME}_replay PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz)
    target_compile_options(${F_NAME}_replay PRIVATE ${sanitize})
    target_link_options(${F_NAME}_replay PRIVATE ${sanitize})
    set_property(GLOBAL APPEND PROPERTY PILCFD_FUZZ_REPLAYS "${F_NAME}|${F_SEEDS}|${F_MUTATIONS}")
  endif()
endfunction()
