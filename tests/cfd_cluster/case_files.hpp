#pragma once
// Scenario text written to a temporary file and loaded: the case tests'
// helpers.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "config/case_config.hpp"
#include "pilcfd/common/config.hpp"

namespace pilcfd::cfd::test {

inline std::filesystem::path write_case(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("pilcfd_cfg_" + name + ".toml");
  std::ofstream(p) << text;
  return p;
}

// The refusal's message, or a test failure if the case loads.
inline std::string refusal(const std::string& name, const std::string& text) {
  try {
    load_case(write_case(name, text));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << name << ": not refused";
  return {};
}

}  // namespace pilcfd::cfd::test
