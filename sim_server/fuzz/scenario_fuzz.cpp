// Fuzz target for the scenario reader (scenario::load_scenario): any file
// must load or be refused with config::ConfigError naming the file, the key
// and the allowed range; never a crash, another exception or an exit.
#include <cstdint>

#include "input_file.hpp"
#include "pilcfd/common/config.hpp"
#include "scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pilcfd::fuzz::InputFile file("scenario.toml");
  try {
    (void)pilcfd::scenario::load_scenario(file.write(data, size));
  } catch (const pilcfd::config::ConfigError&) {
  }
  return 0;
}
