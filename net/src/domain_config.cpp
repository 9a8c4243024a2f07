#include "pilcfd/net/domain_config.hpp"

#include <charconv>
#include <cstdlib>
#include <fstream>

#include "pilcfd/net/error.hpp"

namespace pilcfd::net {

namespace {

std::string trim(const std::string& s) {
  auto b = s.find_first_not_of(" \t\r\n");
  auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

}  // namespace

DomainConfig resolve_domain_config(const char* cyclonedds_uri) {
  DomainConfig cfg;
  if (cyclonedds_uri == nullptr || trim(cyclonedds_uri).empty()) {
    cfg.xml = embedded_loopback_config();
    cfg.origin = "embedded loopback default (deploy/cyclonedds/loopback.xml)";
    return cfg;
  }
  std::string uri = cyclonedds_uri;
  cfg.origin = "CYCLONEDDS_URI=" + uri;
  // Cyclone accepts a comma-separated list of file URIs, bare paths and
  // inline XML fragments (starting with '<').
  std::size_t pos = 0;
  while (pos <= uri.size()) {
    std::size_t comma = uri.find(',', pos);
    std::string item = trim(uri.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    pos = comma == std::string::npos ? uri.size() + 1 : comma + 1;
    if (item.empty() || item.front() == '<') {
      continue;
    }
    std::string path = item.rfind("file://", 0) == 0 ? item.substr(7) : item;
    std::ifstream in(path);
    if (!in) {
      throw NetConfigError("CYCLONEDDS_URI names \"" + path +
                           "\", which does not exist or cannot be read (unset CYCLONEDDS_URI to use "
                           "the embedded loopback configuration, or see deploy/cyclonedds/)");
    }
    cfg.files.push_back(path);
  }
  return cfg;
}

unsigned domain_id_from_env() {
  const char* v = std::getenv("PILCFD_DDS_DOMAIN");
  if (v == nullptr || *v == '\0') {
    return 0;
  }
  unsigned id = 0;
  std::string s = v;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), id);
  if (ec != std::errc() || p != s.data() + s.size() || id > 230) {
    throw NetConfigError("PILCFD_DDS_DOMAIN=\"" + s + "\" is not a domain id in [0, 230]");
  }
  return id;
}

}  // namespace pilcfd::net
