#pragma once
// The run folder a program writes its outputs into (pilcfd-sim run, pilcfd
// run): every run starts from an empty folder, so nothing in it can be left
// over from an earlier run.
//
// prepare_run_folder(dir, overwrite): creates `dir` when it does not exist;
// accepts it when it is an empty folder; when it holds anything, refuses
// (RunFolderError naming the folder and the option) unless `overwrite`, which
// empties it first. A path that exists and is not a folder is refused in
// either case.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace pilcfd::files {

class RunFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Refuses (RunFolderError) what prepare_run_folder would refuse, and
// changes nothing: a program that writes several folders checks them all
// before it makes or clears the first.
inline void check_run_folder(const std::filesystem::path& dir, bool overwrite,
                             const std::string& overwrite_option = "--overwrite") {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) {
    throw RunFolderError(dir.string() + ": exists and is not a folder; give another --out");
  }
  if (fs::is_empty(dir, ec) || overwrite) return;
  throw RunFolderError(dir.string() + ": the run folder holds an earlier run; give an empty or new --out, or " +
                       overwrite_option + " to clear it first");
}

inline void prepare_run_folder(const std::filesystem::path& dir, bool overwrite,
                               const std::string& overwrite_option = "--overwrite") {
  namespace fs = std::filesystem;
  check_run_folder(dir, overwrite, overwrite_option);
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec) throw RunFolderError(dir.string() + ": cannot create the run folder: " + ec.message());
    return;
  }
  for (const auto& e : fs::directory_iterator(dir)) {
    fs::remove_all(e.path(), ec);
    if (ec) throw RunFolderError(e.path().string() + ": cannot clear it (" + overwrite_option + "): " + ec.message());
  }
}

}  // namespace pilcfd::files
