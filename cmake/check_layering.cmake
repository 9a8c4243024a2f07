# cmake -DMANIFEST=<file> [-DSTAMP=<file>] -P check_layering.cmake
#
# Fails (and so fails the build) when a file breaks the rule of its folder.
# MANIFEST has one "rule|path" line per source or header (written by
# PilcfdLayering.cmake). The rules:
#   plain       a physics or logic library: no DDS, MPI, Asio, SDL or HDF5
#               include, and no wall-clock read (STYLE.md: a step is a pure
#               function of state, inputs and dt; clocks are injected)
#   plain_hdf5  plain, except that it may read HDF5 files (the one-way
#               airwake database reader)
#   no_dds      the CFD cluster's own libraries: MPI and HDF5 are theirs,
#               DDS belongs to the bridge node alone
# "DDS" is Cyclone's headers and the DDS half of net/; net/'s clock and
# step-time histogram (pilcfd_timing) carry no DDS.
file(STRINGS "${MANIFEST}" entries)
set(dds_re "#[ \t]*include[ \t]*[<\"](dds/|pilcfd/net/(domain_config|entities|error|header|messages|participant|qos|telemetry))")
set(mpi_re "#[ \t]*include[ \t]*[<\"]mpi\\.h")
set(asio_re "#[ \t]*include[ \t]*[<\"](boost/(asio|beast)|pilcfd/net/(udp|asio_timer))")
set(sdl_re "#[ \t]*include[ \t]*[<\"]SDL")
set(hdf5_re "#[ \t]*include[ \t]*[<\"](hdf5|H5Cpp)")
set(clock_re "steady_clock|system_clock|high_resolution_clock|clock_gettime|gettimeofday|MPI_Wtime")
set(failures "")
foreach(entry IN LISTS entries)
  string(FIND "${entry}" "|" bar)
  string(SUBSTRING "${entry}" 0 ${bar} rule)
  math(EXPR from "${bar} + 1")
  string(SUBSTRING "${entry}" ${from} -1 path)
  # One list element per line: the characters CMake lists treat specially
  # (";" splits, "[" "]" group) are replaced first, so numbering stays true.
  file(READ "${path}" content)
  string(REPLACE ";" "<semicolon>" content "${content}")
  string(REPLACE "[" "<lb>" content "${content}")
  string(REPLACE "]" "<rb>" content "${content}")
  string(REPLACE "\\" "<bs>" content "${content}")
  string(REPLACE "\n" ";" lines "${content}")
  set(checks "")
  if(rule STREQUAL "plain")
    set(checks dds mpi asio sdl hdf5 clock)
  elseif(rule STREQUAL "plain_hdf5")
    set(checks dds mpi asio sdl clock)
  elseif(rule STREQUAL "no_dds")
    set(checks dds asio sdl)
  else()
    message(FATAL_ERROR "layering: unknown rule '${rule}' for ${path}")
  endif()
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    # Comments may name anything; only code counts.
    string(REGEX REPLACE "^[ \t]*//.*" "" code "${line}")
    foreach(c IN LISTS checks)
      if(code MATCHES "${${c}_re}")
        list(APPEND failures "${path}:${n}: a '${rule}' folder may not use ${c}: ${line}")
      endif()
    endforeach()
  endforeach()
endforeach()
if(failures)
  # One line per break (STATUS lines are not re-wrapped), then the error.
  foreach(f IN LISTS failures)
    message(STATUS "layering: ${f}")
  endforeach()
  list(LENGTH failures n_failures)
  message(FATAL_ERROR "layering broken in ${n_failures} place(s) (docs/architecture.md says what each folder may use)")
endif()
if(STAMP)
  file(TOUCH "${STAMP}")
endif()
