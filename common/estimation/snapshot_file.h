#pragma once
// Estimator snapshots on disk: written atomically (temporary file, fsync,
// rename) so a corner killed mid-write leaves the previous snapshot intact;
// read back with every problem (missing, unreadable, not a snapshot)
// reported, never thrown.

#include "suspension/estimator_snapshot.pb.h"

#include <string>

namespace suspension::estimation {

// False with the reason in `why` if it could not be written.
bool save_snapshot(const EstimatorSnapshot& snapshot, const std::string& path, std::string& why);

// False with the reason in `why` (no file, not a snapshot); `snapshot` is
// left cleared then.
bool load_snapshot(const std::string& path, EstimatorSnapshot& snapshot, std::string& why);

}  // namespace suspension::estimation
