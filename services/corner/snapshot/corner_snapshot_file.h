#pragma once
// A corner's snapshot on disk (corner/core/corner_core.h: its estimator's
// state and its diagnosis' references), as the `EstimatorSnapshot` message
// of idl/proto/suspension/estimator_snapshot.proto: written atomically
// (temporary file, fsync, rename) so a corner killed mid-write leaves the
// previous snapshot intact; read back with every problem (missing,
// unreadable, not a snapshot) reported, never thrown. The conversion to
// and from the message lives here only: the cores keep plain structs.

#include "corner/core/corner_core.h"

#include "suspension/estimator_snapshot.pb.h"

#include <string>

namespace suspension::corner {

estimation::EstimatorSnapshot to_message(const CornerSnapshot& snapshot);
CornerSnapshot from_message(const estimation::EstimatorSnapshot& message);

// False with the reason in `why` if it could not be written.
bool save_snapshot(const CornerSnapshot& snapshot, const std::string& path, std::string& why);

// False with the reason in `why` (no file, not a snapshot); `snapshot` is
// left as it was then.
bool load_snapshot(const std::string& path, CornerSnapshot& snapshot, std::string& why);

}  // namespace suspension::corner
