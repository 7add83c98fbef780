#pragma once
// Paths the programs write and read are regular files, and reads are
// bounded. A report "written" to /dev/full replaced the device node with a
// regular file (the write went to a temporary that was renamed over it); a
// snapshot path naming a FIFO hung the corner at start; --config /dev/zero
// read until killed (issue 22). Each check says what the path is instead.

#include <cstdint>
#include <filesystem>
#include <string>
#include <system_error>

namespace suspension::files {

inline const char* kind_of(const std::filesystem::file_status& status) {
  using std::filesystem::file_type;
  switch (status.type()) {
    case file_type::directory:
      return "a directory";
    case file_type::character:
      return "a character device";
    case file_type::block:
      return "a block device";
    case file_type::fifo:
      return "a FIFO";
    case file_type::socket:
      return "a socket";
    case file_type::symlink:
      return "a symbolic link";
    default:
      return "not a regular file";
  }
}

// A path the program may create or replace: absent (in an existing
// folder) or a regular file. Symbolic links are followed.
inline bool writable_output(const std::string& path, std::string& why) {
  if (path.empty()) {
    why = "cannot write '': an empty path";
    return false;
  }
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status)) {
    if (!std::filesystem::is_regular_file(status)) {
      why = "cannot write '" + path + "': it is " + kind_of(status) + ", not a regular file";
      return false;
    }
    return true;
  }
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
    why = "cannot write '" + path + "': its folder does not exist";
    return false;
  }
  return true;
}

// A path the program reads whole: an existing regular file of at most
// `max_bytes`. `missing` is set (and false returned) when it does not exist.
inline bool readable_input(const std::string& path, std::uintmax_t max_bytes, std::string& why,
                           bool* missing = nullptr) {
  if (missing != nullptr) *missing = false;
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    if (missing != nullptr) *missing = true;
    why = "no file at '" + path + "'";
    return false;
  }
  if (!std::filesystem::is_regular_file(status)) {
    why = "'" + path + "' is " + kind_of(status) + ", not a regular file: refused as an input";
    return false;
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > max_bytes) {
    why = "'" + path + "' has " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
          " it may have";
    return false;
  }
  return true;
}

}  // namespace suspension::files
