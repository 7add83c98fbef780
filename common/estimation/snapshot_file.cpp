#include "estimation/snapshot_file.h"

#include "files/regular_file.h"

#include <fcntl.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace suspension::estimation {

bool save_snapshot(const EstimatorSnapshot& snapshot, const std::string& path, std::string& why) {
  std::string bytes;
  if (!snapshot.SerializeToString(&bytes)) {
    why = "cannot serialise the snapshot";
    return false;
  }
  if (!files::writable_output(path, why)) return false;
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

bool load_snapshot(const std::string& path, EstimatorSnapshot& snapshot, std::string& why) {
  snapshot.Clear();
  // A snapshot is a few kB; a FIFO or device here would hang the start.
  constexpr std::uintmax_t kMaxSnapshotBytes = 16u << 20;
  bool missing = false;
  if (!files::readable_input(path, kMaxSnapshotBytes, why, &missing)) {
    if (missing) why = "no snapshot at '" + path + "'";
    return false;
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    why = "no snapshot at '" + path + "'";
    return false;
  }
  std::ostringstream bytes;
  bytes << file.rdbuf();
  if (!snapshot.ParseFromString(bytes.str()) || !snapshot.has_format_version()) {
    snapshot.Clear();
    why = "'" + path + "' is not an estimator snapshot";
    return false;
  }
  return true;
}

}  // namespace suspension::estimation
