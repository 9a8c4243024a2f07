# Every project target links pilcfd_warnings: warning-free with -Wall -Wextra
# is a requirement, and PILCFD_WERROR (on in CI presets) makes it enforced.
option(PILCFD_WERROR "Treat warnings as errors" OFF)
add_library(pilcfd_warnings INTERFACE)
target_compile_options(pilcfd_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra>
  $<$<BOOL:${PILCFD_WERROR}>:-Werror>)
# Asio: no deprecated interfaces (io_service is gone in newer Boost).
target_compile_definitions(pilcfd_warnings INTERFACE BOOST_ASIO_NO_DEPRECATED)
