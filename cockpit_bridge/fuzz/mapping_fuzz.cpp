// Fuzz target for the cockpit mapping TOML (inceptor/mapping.cpp): any text
// must be read into a Mapping or refused with config::ConfigError (file, key,
// allowed range), never crash; and a mapping that is accepted must survive
// its own writer: write_mapping's text parses again to the same text.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "inceptor/mapping.hpp"
#include "pilcfd/common/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  pilcfd::cockpit::Mapping m;
  try {
    m = pilcfd::cockpit::parse_mapping(text, "fuzz.toml");
  } catch (const pilcfd::config::ConfigError&) {
    return 0;  // refused with a message: what a bad file must get
  }
  const std::string written = pilcfd::cockpit::write_mapping(m);
  try {
    const std::string again = pilcfd::cockpit::write_mapping(pilcfd::cockpit::parse_mapping(written, "rewritten.toml"));
    if (again != written) {
      std::fprintf(stderr, "write_mapping is not stable:\n%s\n---\n%s\n", written.c_str(), again.c_str());
      std::abort();
    }
  } catch (const pilcfd::config::ConfigError& e) {
    std::fprintf(stderr, "an accepted mapping, written back, is refused: %s\n%s\n", e.what(), written.c_str());
    std::abort();
  }
  return 0;
}
