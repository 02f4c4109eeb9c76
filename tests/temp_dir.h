// A per-process scratch folder for tests, removed when the process exits.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace ofs::testing {

// <system temp>/ofs_<tag>_<pid>, created on first use; the same path for every call with
// the same tag (use one tag per test program).
inline std::filesystem::path temp_dir(const std::string& tag) {
  static struct Dir {
    std::filesystem::path path;
    explicit Dir(const std::string& t)
        : path(std::filesystem::temp_directory_path() / ("ofs_" + t + "_" + std::to_string(::getpid()))) {
      std::filesystem::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  } dir(tag);
  return dir.path;
}

}  // namespace ofs::testing
