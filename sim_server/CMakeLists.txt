# Flight-dynamics host: fdm/ (the model, a plain library), control/ (NLDI),
# scenario/ (the scenario file and the reference trajectory), executive/
# (flight set-up, the flight executive, its observers and checks, pacing),
# output/ (the run folder's writers), coupling/ (the flight model's side of
# the CFD coupling), the pilcfd-sim executable (app/) and engineering tools
# (tools/); the launcher (launcher/) is added from the top level, as it
# needs the CFD too. fdm and control depend on none of the others.
add_subdirectory(fdm)
add_subdirectory(control)
add_subdirectory(scenario)
add_subdirectory(executive)
add_subdirectory(output)
add_subdirectory(coupling)
add_subdirectory(app)
add_subdirectory(tools)
add_subdirectory(fuzz)
