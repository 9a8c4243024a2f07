#include "pilcfd/net/error.hpp"

#include <dds/dds.h>

namespace pilcfd::net {

DdsError::DdsError(std::string call, std::int32_t retcode)
    : std::runtime_error(call + " failed: " + dds_strretcode(retcode) + " (" +
                         std::to_string(retcode) + ")"),
      m_call(std::move(call)),
      m_retcode(retcode) {}

std::int32_t check(std::int32_t rc, const char* call) {
  if (rc < 0) {
    throw DdsError(call, rc);
  }
  return rc;
}

}  // namespace pilcfd::net
