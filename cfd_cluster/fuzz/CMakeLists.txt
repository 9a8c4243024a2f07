# Fuzz targets of the CFD side (cmake/PilcfdFuzz.cmake, docs/cockpit.md "Fuzzing"):
#   pilcfd_case_fuzz      the case reader (seeds: scenario files with [cfd] sections)
#   pilcfd_exchange_fuzz  the bridge <-> manager exchange messages, MPI words
#                         and text files (seeds: seeds/exchange, from make_seeds.py)
pilcfd_add_fuzz_target(NAME pilcfd_case_fuzz SOURCES case_fuzz.cpp LIBS pilcfd_cfd_config
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/case MUTATIONS 3000)
pilcfd_add_fuzz_target(NAME pilcfd_exchange_fuzz SOURCES exchange_fuzz.cpp LIBS pilcfd_cfd_exchange
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/exchange MUTATIONS 5000)
