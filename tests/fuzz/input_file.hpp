#pragma once
// A fuzz input as a file, for the readers that take a path (scenario, CFD
// case, exchange text files): one private folder per process, made on first
// use and removed at exit; the file is rewritten for every input.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace pilcfd::fuzz {

class InputFile {
 public:
  explicit InputFile(const std::string& name) {
    std::string tmpl = (std::filesystem::temp_directory_path() / "pilcfd-fuzz-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + tmpl);
    m_dir = tmpl;
    m_file = m_dir / name;
  }
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove_all(m_dir, ec);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  const std::filesystem::path& write(const std::uint8_t* data, std::size_t size) {
    std::ofstream out(m_file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return m_file;
  }

 private:
  std::filesystem::path m_dir, m_file;
};

}  // namespace pilcfd::fuzz
