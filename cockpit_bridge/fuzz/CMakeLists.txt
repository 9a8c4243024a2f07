# Fuzz targets of the cockpit bridge (cmake/PilcfdFuzz.cmake, docs/cockpit.md):
#   pilcfd_decoders_fuzz  every image-generator / inceptor packet decoder
#                         (FlightGear native controls and FDM, X-Plane VEHX,
#                         the rotor line) on one datagram, invariants checked
#   pilcfd_mapping_fuzz   the mapping TOML reader and writer
# Seeds: seeds/decoders from make_seeds.py, seeds/mapping the mappings in data/cockpit.
pilcfd_add_fuzz_target(NAME pilcfd_decoders_fuzz SOURCES decoders_fuzz.cpp LIBS pilcfd::cockpit
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/decoders MUTATIONS 20000)
pilcfd_add_fuzz_target(NAME pilcfd_mapping_fuzz SOURCES mapping_fuzz.cpp LIBS pilcfd::cockpit
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/mapping MUTATIONS 3000)
