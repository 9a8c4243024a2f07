#pragma once
// Small helpers the tests share: a file's whole text, one replacement in a
// scenario text that must find its target, and a command line's exit
// status with its output (stdout and stderr joined).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pilcfd::test {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces the first `from` in `text`; a test fails when there is none (the
// file it edits changed under it).
inline void replace_once(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

// Runs `cmd` through the shell; its exit status (-1 when it did not exit),
// and its output in `out` when given.
inline int shell(const std::string& cmd, std::string* out = nullptr) {
  FILE* f = popen((cmd + " 2>&1").c_str(), "r");
  std::string text;
  char buf[4096];
  while (f != nullptr && fgets(buf, sizeof buf, f) != nullptr) text += buf;
  const int status = f != nullptr ? pclose(f) : -1;
  if (out != nullptr) *out = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace pilcfd::test
