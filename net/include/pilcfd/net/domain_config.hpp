#pragma once
// Which Cyclone DDS configuration a process uses.
//
// CYCLONEDDS_URI unset or empty: the project's loopback configuration
// (deploy/cyclonedds/loopback.xml, embedded at build time), so a whole local
// topology starts with no setup. CYCLONEDDS_URI set: Cyclone's own rules
// apply, but first every file it names is checked to exist and be readable,
// so a typo gives one clear error naming the file instead of a bare
// "DDS_RETCODE_ERROR" from participant creation.

#include <optional>
#include <string>
#include <vector>

namespace pilcfd::net {

// The embedded copy of deploy/cyclonedds/loopback.xml.
const std::string& embedded_loopback_config();

struct DomainConfig {
  // XML to pass to dds_create_domain, or nullopt to let Cyclone read
  // CYCLONEDDS_URI itself.
  std::optional<std::string> xml;
  // Human-readable origin for messages ("embedded loopback default" or the URI).
  std::string origin;
  // Files the URI names (checked to exist).
  std::vector<std::string> files;
};

// Resolves the configuration from the value of CYCLONEDDS_URI (nullptr when
// unset). Throws NetConfigError naming a missing or unreadable file.
DomainConfig resolve_domain_config(const char* cyclonedds_uri);

// The domain id: PILCFD_DDS_DOMAIN if set (0..230), else 0. Throws
// NetConfigError on a malformed value.
unsigned domain_id_from_env();

}  // namespace pilcfd::net
