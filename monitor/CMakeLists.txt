# monitor/: pilcfd-monitor, an application over the DDS layer (net/).
#   pilcfd_monitor    the metrics (matching, percentiles, rates, series), the reports
#                     (JSON, Prometheus, CSV, terminal) and the slice image; no DDS,
#                     sockets or clocks inside (unit-tested on synthetic streams)
#   pilcfd-monitor    the executable: DDS readers -> metrics, Boost.Beast dashboard
#   pilcfd-monitor-load  a synthetic topology with scripted timing (tests, benchmark)
# libpng renders the CFD slice images (GLOBAL: the tests decode them too).
find_package(PNG QUIET GLOBAL)
if(NOT PNG_FOUND)
  message(FATAL_ERROR "pilcfd: dependency 'PNG' not found; run deploy/install-deps.sh as root")
endif()

add_library(pilcfd_monitor STATIC
  src/distribution.cpp src/sequence_streams.cpp src/matchers.cpp src/progress.cpp
  src/series.cpp src/metrics.cpp src/report.cpp src/slice_image.cpp src/clock_offsets.cpp)
add_library(pilcfd::monitor ALIAS pilcfd_monitor)
target_include_directories(pilcfd_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pilcfd_monitor PUBLIC pilcfd::timing nlohmann_json::nlohmann_json
  PRIVATE pilcfd::common PNG::PNG pilcfd_warnings)

# The dashboard's files are compiled into the executable (no install path to find).
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(web_assets
  "${web}/index.html|/|text/html"
  "${web}/dashboard.js|/dashboard.js|text/javascript"
  "${web}/dashboard.css|/dashboard.css|text/css"
  "${web}/vendor/uplot/uPlot.iife.min.js|/vendor/uPlot.iife.min.js|text/javascript"
  "${web}/vendor/uplot/uPlot.min.css|/vendor/uPlot.min.css|text/css"
  "${web}/vendor/uplot/LICENSE|/vendor/uPlot.LICENSE|text/plain")
set(web_files "")
foreach(a IN LISTS web_assets)
  string(REPLACE "|" ";" parts "${a}")
  list(GET parts 0 f)
  list(APPEND web_files ${f})
endforeach()
# Entries travel to the script joined by "^" (a ';' would split the command line).
list(JOIN web_assets "^" web_assets_arg)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp "-DASSETS=${web_assets_arg}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/app/embed_assets.cmake
  DEPENDS ${web_files} ${CMAKE_CURRENT_SOURCE_DIR}/app/embed_assets.cmake
  COMMENT "Embedding the monitor dashboard's web files"
  VERBATIM)

add_executable(pilcfd-monitor app/main.cpp app/monitor_run.cpp app/dds_feed.cpp app/http_server.cpp app/dashboard.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
target_include_directories(pilcfd-monitor PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)
target_link_libraries(pilcfd-monitor PRIVATE pilcfd::monitor pilcfd::net pilcfd::common Boost::headers
  Threads::Threads CLI11::CLI11 nlohmann_json::nlohmann_json pilcfd_warnings)
install(TARGETS pilcfd-monitor)

add_executable(pilcfd-monitor-load load/monitor_load.cpp)
target_link_libraries(pilcfd-monitor-load PRIVATE pilcfd::net pilcfd::common CLI11::CLI11 nlohmann_json::nlohmann_json
  pilcfd_warnings)
