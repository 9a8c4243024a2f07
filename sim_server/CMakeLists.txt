# Flight-dynamics host: fdm/ (the model, a plain library), control/ (NLDI),
# and the pilcfd-sim executable.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fdm/CMakeLists.txt)
  add_subdirectory(fdm)
endif()
