#include "pilcfd/common/scenario_sections.hpp"

#include <stdexcept>

#include "pilcfd/common/config.hpp"

namespace pilcfd::scenario_file {

void leave_to_other_reader(const config::Table& root, Owner reader) {
  if (reader != Owner::flight && reader != Owner::cfd)
    throw std::invalid_argument("leave_to_other_reader: the reader is Owner::flight or Owner::cfd");
  for (const Entry& s : k_sections)
    if (s.owner != reader && s.owner != Owner::shared && root.has(s.name)) root.mark_used(s.name);
  if (!root.has(section("environment"))) return;
  const config::Table env = root.table(section("environment"));
  for (const Entry& k : k_environment_keys)
    if (k.owner != reader && k.owner != Owner::both && env.has(k.name)) env.mark_used(k.name);
}

}  // namespace pilcfd::scenario_file
