# Fuzz target of the subscribers' sample checks (cmake/PilcfdFuzz.cmake,
# docs/cockpit.md "Fuzzing"): CDR bytes -> Cyclone's checks and decoding ->
# the net layer's validation. pilcfd_make_sample_seeds (built on demand)
# rewrites the checked-in seeds.
pilcfd_add_fuzz_target(NAME pilcfd_samples_fuzz SOURCES samples_fuzz.cpp LIBS pilcfd::net
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds MUTATIONS 20000)
add_executable(pilcfd_make_sample_seeds EXCLUDE_FROM_ALL make_sample_seeds.cpp)
target_link_libraries(pilcfd_make_sample_seeds PRIVATE pilcfd::net pilcfd_warnings)
