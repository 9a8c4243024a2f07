#pragma once
// What the parts of pilcfd-cockpit's node share: its log line on stderr, a
// number in a message, and a UDP destination read from the options or the
// mapping file with an error that names where it came from.

#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>

#include "pilcfd/common/config.hpp"
#include "pilcfd/net/udp.hpp"

namespace pilcfd::cockpit_app {

inline void report(const std::string& what) { std::cerr << "pilcfd-cockpit: " << what << std::endl; }

// `value` through a printf format of one double ("%.1f").
inline std::string format_number(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

// The endpoint of a destination, or a config::ConfigError naming `where`.
inline boost::asio::ip::udp::endpoint endpoint_of(const std::string& text, const std::string& where) {
  try {
    return net::parse_udp_endpoint(text);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(where + ": " + e.what());
  }
}

}  // namespace pilcfd::cockpit_app
