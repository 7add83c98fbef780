#include "estimation/snapshot_file.h"

#include "files/atomic_file.h"

namespace suspension::estimation {

bool save_snapshot(const EstimatorSnapshot& snapshot, const std::string& path, std::string& why) {
  std::string bytes;
  if (!snapshot.SerializeToString(&bytes)) {
    why = "cannot serialise the snapshot";
    return false;
  }
  return files::replace_file(path, bytes, why);
}

bool load_snapshot(const std::string& path, EstimatorSnapshot& snapshot, std::string& why) {
  snapshot.Clear();
  // A snapshot is a few kB; a FIFO or device here would hang the start.
  constexpr std::uintmax_t kMaxSnapshotBytes = 16u << 20;
  bool missing = false;
  std::string bytes;
  if (!files::read_small_file(path, kMaxSnapshotBytes, bytes, why, &missing)) {
    if (missing) why = "no snapshot at '" + path + "'";
    return false;
  }
  if (!snapshot.ParseFromString(bytes) || !snapshot.has_format_version()) {
    snapshot.Clear();
    why = "'" + path + "' is not an estimator snapshot";
    return false;
  }
  return true;
}

}  // namespace suspension::estimation
