#include "pilcfd/common/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace pilcfd::files {

namespace {

std::string reason() { return std::strerror(errno); }

// fsync of a file that the stream has closed: the data is on the disk
// before the rename makes it visible under the final name.
void sync_file(const std::filesystem::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error(p.string() + ": cannot reopen to sync: " + reason());
  const int rc = ::fsync(fd);
  const std::string why = rc != 0 ? reason() : std::string();
  ::close(fd);
  if (rc != 0) throw std::runtime_error(p.string() + ": cannot sync: " + why);
}

void remove_quietly(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::remove(p, ec);
}

}  // namespace

std::filesystem::path temporary_for(const std::filesystem::path& final_path) {
  return std::filesystem::path(final_path.string() + ".tmp");
}

void commit(const std::filesystem::path& temporary, const std::filesystem::path& final_path) {
  std::error_code ec;
  std::filesystem::rename(temporary, final_path, ec);
  if (ec) {
    remove_quietly(temporary);
    throw std::runtime_error(final_path.string() + ": cannot move " + temporary.string() + " into place: " +
                             ec.message());
  }
}

void write_atomically(const std::filesystem::path& final_path, const std::function<void(std::ostream&)>& write) {
  const auto tmp = temporary_for(final_path);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw std::runtime_error(final_path.string() + ": cannot open " + tmp.string() + ": " + reason());
      write(out);
      out.flush();
      if (!out) throw std::runtime_error(final_path.string() + ": writing " + tmp.string() + " failed: " + reason());
      out.close();
      if (!out) throw std::runtime_error(final_path.string() + ": closing " + tmp.string() + " failed: " + reason());
    }
    sync_file(tmp);
  } catch (...) {
    remove_quietly(tmp);
    throw;
  }
  commit(tmp, final_path);
}

void write_text_atomically(const std::filesystem::path& final_path, std::string_view text) {
  write_atomically(final_path, [&](std::ostream& o) { o.write(text.data(), static_cast<std::streamsize>(text.size())); });
}

void write_bytes_atomically(const std::filesystem::path& final_path, const Bytes* pieces, std::size_t count) {
  write_atomically(final_path, [&](std::ostream& o) {
    for (std::size_t i = 0; i < count; ++i) {
      o.write(static_cast<const char*>(pieces[i].data), static_cast<std::streamsize>(pieces[i].size));
    }
  });
}

void write_bytes_atomically(const std::filesystem::path& final_path, std::initializer_list<Bytes> pieces) {
  write_bytes_atomically(final_path, pieces.begin(), pieces.size());
}

}  // namespace pilcfd::files
