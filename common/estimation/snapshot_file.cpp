#include "estimation/snapshot_file.h"

#include "files/message_file.h"

namespace suspension::estimation {

bool save_snapshot(const EstimatorSnapshot& snapshot, const std::string& path, std::string& why) {
  return files::save_message(snapshot, path, why);
}

bool load_snapshot(const std::string& path, EstimatorSnapshot& snapshot, std::string& why) {
  return files::load_message(path, "estimator snapshot", snapshot, why);
}

}  // namespace suspension::estimation
