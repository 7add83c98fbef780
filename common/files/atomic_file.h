#pragma once
// Small state files (estimator snapshots, fault memories) written so that a
// process killed mid-write leaves the previous file intact: a temporary in
// the same folder, fsync, rename over the old one. Read back bounded, every
// problem reported in `why`, never thrown.

#include "files/regular_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace suspension::files {

inline bool replace_file(const std::string& path, const std::string& bytes, std::string& why) {
  if (!writable_output(path, why)) return false;
  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    why = "cannot write '" + temporary + "': " + std::strerror(errno);
    return false;
  }
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      why = "cannot write '" + temporary + "': " + std::strerror(errno);
      ::close(fd);
      return false;
    }
    written += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!synced || std::rename(temporary.c_str(), path.c_str()) != 0) {
    why = "cannot replace '" + path + "': " + std::strerror(errno);
    return false;
  }
  return true;
}

// The whole file, at most max_bytes; `missing` (if given) says the path
// does not exist, so the caller can tell a first start from a problem.
inline bool read_small_file(const std::string& path, std::uintmax_t max_bytes, std::string& bytes, std::string& why,
                            bool* missing = nullptr) {
  bytes.clear();
  if (!readable_input(path, max_bytes, why, missing)) return false;
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    why = "cannot read '" + path + "'";
    return false;
  }
  std::ostringstream content;
  content << file.rdbuf();
  bytes = content.str();
  return true;
}

}  // namespace suspension::files
