// A corner's snapshot in its file (services/corner/snapshot): every field
// of the plain structs survives the message and the file, a message read
// and written again is the same bytes (snapshots written before the plain
// structs still restore), and bad files are reported, never thrown.

#include "corner/snapshot/corner_snapshot_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace suspension::corner {
namespace {

using estimation::CornerEstimator;
using estimation::CornerEstimatorParams;

CornerEstimatorParams params(const std::string& corner) {
  CornerEstimatorParams p;
  p.settings.damper_model = estimation::DamperModelKind::kLinear;
  p.settings.min_speed_mps = 0;
  p.spring_stiffness_npm = 20000;
  p.nominal_body_mass_kg = 350;
  p.corner_id = corner;
  return p;
}

CornerSnapshot snapshot_of(const CornerEstimator& estimator) {
  return {estimator.snapshot(2.0), std::nullopt};
}

// Every field its own value, so that a field left out of the conversion,
// or two swapped, shows.
diagnosis::DiagnosisReferences distinct_references() {
  diagnosis::DiagnosisReferences r;
  r.spring_stiffness_npm = 20001;
  r.nominal_damping_nspm = 1502;
  r.sample_period_s = 0.003;
  r.body_mass_kg = 354;
  r.residual_mean = 0.05;
  r.residual_mean_spread = 0.06;
  r.residual_variance = 0.07;
  r.residual_variance_spread = 0.08;
  r.excitation_mps = 0.09;
  r.accel_mean_mps2 = 0.10;
  r.accel_mean_spread_mps2 = 0.11;
  r.signature_estimator = {"DSFI", 2, {12, 13}, {14, 15, 16, 17}, {18, 19}, {20, 21, 22, 23}, {24, 25}};
  r.signature_updates = 26;
  r.signature_reference_set = true;
  r.reference_spring_stiffness_npm = 27;
  r.reference_damping_compression_nspm = 28;
  r.reference_damping_rebound_nspm = 29;
  r.reference_friction_compression_n = 30;
  r.reference_friction_rebound_n = 31;
  r.relearns = 32;
  return r;
}

TEST(CornerSnapshotFile, EveryFieldSurvivesTheMessageAndTheMessageItsReading) {
  CornerEstimator trained(params("FL"));
  for (int k = 0; k < 2000; ++k) {
    trained.step(std::sin(0.01 * k) * 2.0, NAN, 0.01 * std::cos(0.03 * k), 10.0, k * 0.001);
  }
  CornerSnapshot snapshot{trained.snapshot(2.0), distinct_references()};
  ASSERT_FALSE(snapshot.estimator.estimator.noise_matrix.empty());
  EXPECT_EQ(from_message(to_message(snapshot)), snapshot);
  const auto message = to_message(snapshot);
  EXPECT_EQ(to_message(from_message(message)).SerializeAsString(), message.SerializeAsString());
  EXPECT_EQ(message.diagnosis().relearns(), 32u);
  EXPECT_EQ(message.diagnosis().signature_estimator().noise_rhs(1), 25);
  // Without references: none in the message, none read back.
  snapshot.diagnosis.reset();
  EXPECT_FALSE(to_message(snapshot).has_diagnosis());
  EXPECT_EQ(from_message(to_message(snapshot)), snapshot);
}

TEST(Snapshot, FileRoundTripAndBadFilesAreReportedNotThrown) {
  const auto dir = std::filesystem::temp_directory_path() / ("snapshot_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "FL.snapshot").string();
  CornerEstimator trained(params("FL"));
  for (int k = 0; k < 2000; ++k)
    trained.step(std::sin(0.01 * k) * 2.0, NAN, 0.01 * std::cos(0.03 * k), 10.0, k * 0.001);
  std::string why;
  ASSERT_TRUE(save_snapshot(snapshot_of(trained), path, why)) << why;
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  CornerSnapshot loaded;
  ASSERT_TRUE(load_snapshot(path, loaded, why)) << why;
  CornerEstimator restored(params("FL"));
  ASSERT_TRUE(restored.restore(loaded.estimator, why)) << why;
  EXPECT_EQ(loaded, snapshot_of(trained));
  EXPECT_DOUBLE_EQ(restored.estimates().parameters.damping_compression_nspm,
                   trained.estimates().parameters.damping_compression_nspm);

  EXPECT_FALSE(load_snapshot((dir / "missing").string(), loaded, why));
  EXPECT_NE(why.find("no estimator snapshot at"), std::string::npos) << why;
  { std::ofstream((dir / "garbage").string()) << "this is not a protobuf \xff\xfe"; }
  EXPECT_FALSE(load_snapshot((dir / "garbage").string(), loaded, why));
  EXPECT_NE(why.find("not an estimator snapshot"), std::string::npos) << why;
  EXPECT_FALSE(save_snapshot(snapshot_of(trained), (dir / "no/such/dir/x").string(), why));
  EXPECT_NE(why.find("cannot write"), std::string::npos) << why;
  // Issue 22: --snapshot /dev/null replaced the device with a file; a FIFO
  // hung the corner at start. Both are refused, saying what they are.
  EXPECT_FALSE(save_snapshot(snapshot_of(trained), "/dev/null", why));
  EXPECT_NE(why.find("a character device"), std::string::npos) << why;
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
  const auto fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_FALSE(load_snapshot(fifo.string(), loaded, why));  // returns: never opened
  EXPECT_NE(why.find("a FIFO"), std::string::npos) << why;
  EXPECT_FALSE(save_snapshot(snapshot_of(trained), fifo.string(), why));
  EXPECT_NE(why.find("a FIFO"), std::string::npos) << why;
  EXPECT_FALSE(load_snapshot(dir.string(), loaded, why));
  EXPECT_NE(why.find("a directory"), std::string::npos) << why;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace suspension::corner
