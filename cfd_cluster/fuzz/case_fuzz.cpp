// Fuzz target for the CFD case reader (cfd::load_case, the [cfd] half of a
// scenario file): any file must load or be refused with config::ConfigError
// naming the file, the key and the allowed range; never a crash, another
// exception or an exit.
#include <cstdint>

#include "config/case_config.hpp"
#include "input_file.hpp"
#include "pilcfd/common/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pilcfd::fuzz::InputFile file("case.toml");
  try {
    (void)pilcfd::cfd::load_case(file.write(data, size));
  } catch (const pilcfd::config::ConfigError&) {
  }
  return 0;
}
