# The message types of every topic (spec README "Topics"), one IDL file per
# family. idlc generates C into the build tree only; pilcfd_idl is the one
# library that holds them.
set(PILCFD_IDL_FILES
  header.idl pilot_input.idl aircraft_state.idl rotor_sources.idl
  flow_samples.idl telemetry.idl sim_command.idl interop_state.idl
  clock_probe.idl)
list(TRANSFORM PILCFD_IDL_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
idlc_generate(TARGET pilcfd_idl_gen FILES ${PILCFD_IDL_FILES}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}
  WARNINGS no-implicit-extensibility)

# idlc_generate makes an INTERFACE target whose sources every consumer would
# compile again; compile them once into a static library instead.
get_target_property(PILCFD_IDL_SOURCES pilcfd_idl_gen INTERFACE_SOURCES)
get_target_property(PILCFD_IDL_INCLUDE pilcfd_idl_gen INTERFACE_INCLUDE_DIRECTORIES)
add_library(pilcfd_idl STATIC ${PILCFD_IDL_SOURCES})
add_library(pilcfd::idl ALIAS pilcfd_idl)
add_dependencies(pilcfd_idl pilcfd_idl_gen_generate)
target_include_directories(pilcfd_idl PUBLIC ${PILCFD_IDL_INCLUDE})
target_link_libraries(pilcfd_idl PUBLIC CycloneDDS::ddsc)
