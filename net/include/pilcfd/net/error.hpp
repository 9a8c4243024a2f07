#pragma once
// Error translation for the Cyclone DDS C API: every negative return code
// becomes a DdsError carrying the call that failed and dds_strretcode's text.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace pilcfd::net {

class DdsError : public std::runtime_error {
 public:
  DdsError(std::string call, std::int32_t retcode);
  const std::string& call() const { return m_call; }
  std::int32_t retcode() const { return m_retcode; }

 private:
  std::string m_call;
  std::int32_t m_retcode;
};

// Configuration problems (CYCLONEDDS_URI pointing at a missing or broken file).
class NetConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A topic name used with two different types in one participant (Cyclone
// itself would allow it and the two would silently never match).
class TopicTypeError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// Returns `rc` when it is non-negative (an entity handle or a count), throws
// DdsError naming `call` otherwise.
std::int32_t check(std::int32_t rc, const char* call);

}  // namespace pilcfd::net
