#pragma once
// Writing a file into place: the one way every pilcfd program writes an
// output that another program (or a person) may read while it runs.
//
// The data goes to a temporary beside the final name (same directory, so the
// rename is atomic on POSIX), is flushed and synced, and only a complete,
// checked write is renamed over the final name. A reader therefore sees the
// old file or the new one, never half of one; a failed write leaves no
// temporary behind and throws std::runtime_error naming the file and the
// system's reason.

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string_view>

namespace pilcfd::files {

// The temporary a write into `final_path` goes through: "<final>.tmp".
std::filesystem::path temporary_for(const std::filesystem::path& final_path);

// Renames a complete temporary over `final_path`. On failure removes the
// temporary and throws naming both paths.
void commit(const std::filesystem::path& temporary, const std::filesystem::path& final_path);

// Writes what `write` puts into the stream, then commits it. Throws (and
// leaves nothing under either name from this call) if the stream fails or
// `write` throws.
void write_atomically(const std::filesystem::path& final_path, const std::function<void(std::ostream&)>& write);

// write_atomically for a text already in memory.
void write_text_atomically(const std::filesystem::path& final_path, std::string_view text);

// write_atomically for raw bytes in several pieces (binary records): each
// (data, bytes) piece in order, then fsync, then commit.
struct Bytes {
  const void* data;
  std::size_t size;
};
void write_bytes_atomically(const std::filesystem::path& final_path, std::initializer_list<Bytes> pieces);
void write_bytes_atomically(const std::filesystem::path& final_path, const Bytes* pieces, std::size_t count);

}  // namespace pilcfd::files
