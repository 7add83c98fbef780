// The fault memory's status byte through confirm, heal, aging and clear
// (ISO 14229-1 Annex D), its records and its restore.
#include "diagnosis/fault_memory.h"
#include "diagnosis/fault_memory_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace suspension::diagnosis {
namespace {

namespace bits = dtc_status;

constexpr std::uint32_t kStuck = 107;  // FL SENSOR_STUCK
constexpr std::uint32_t kWorn = 120;   // FL DAMPING_CHANGE

FaultMemory make_memory(std::uint32_t aging = 3, std::uint32_t warning_off = 2) {
  FaultMemoryParams p;
  p.pass_delay_s = 1.0;
  p.aging_cycles = aging;
  p.warning_off_cycles = warning_off;
  return FaultMemory(p, {{kStuck, config::SENSOR_STUCK, true}, {kWorn, config::DAMPING_CHANGE, false}});
}

FreezeFrame frame(double deflection_m) {
  FreezeFrame f;
  f.deflection_m = deflection_m;
  f.damping_command_nspm = 1500;
  return f;
}

// Reports `result` for `code` every 10 ms over [from_s, to_s).
void hold(FaultMemory& m, std::uint32_t code, TestResult result, double from_s, double to_s, double deflection = 0) {
  for (double t = from_s; t < to_s - 1e-9; t += 0.01) m.report(code, result, t, frame(deflection));
}

std::uint8_t status(const FaultMemory& m, std::uint32_t code) {
  return m.find(code)->status;
}

TEST(FaultMemory, StartsUntestedAfterClearState) {
  FaultMemory m = make_memory();
  EXPECT_EQ(status(m, kStuck), 0x50);
  EXPECT_EQ(m.stored_count(), 0u);
  EXPECT_EQ(m.cycle(), 0u);
  EXPECT_FALSE(m.cycle_open());
  m.begin_cycle();
  EXPECT_EQ(m.cycle(), 1u);
  EXPECT_EQ(status(m, kStuck), 0x50);
  EXPECT_FALSE(m.find(kStuck)->stored());
}

TEST(FaultMemory, CleanTestPassesOnlyAfterThePassDelay) {
  FaultMemory m = make_memory();
  m.begin_cycle();
  hold(m, kStuck, TestResult::kClean, 0, 0.5);
  EXPECT_EQ(status(m, kStuck), 0x50) << "not yet a pass";
  hold(m, kStuck, TestResult::kSymptom, 0.5, 0.6);
  hold(m, kStuck, TestResult::kClean, 0.6, 1.5);
  EXPECT_EQ(status(m, kStuck), 0x50) << "a symptom restarts the pass delay";
  hold(m, kStuck, TestResult::kClean, 1.5, 1.7);
  EXPECT_EQ(status(m, kStuck), 0x00) << "passed: both not-completed bits cleared";
}

TEST(FaultMemory, ConfirmationSetsTheFailureBitsAndTheRecord) {
  FaultMemory m = make_memory();
  m.begin_cycle();
  EXPECT_TRUE(m.report(kStuck, TestResult::kFailed, 2.5, frame(0.012)));
  const DtcRecord& r = *m.find(kStuck);
  EXPECT_EQ(r.status, bits::kTestFailed | bits::kTestFailedThisOperationCycle | bits::kPendingDtc |
                          bits::kConfirmedDtc | bits::kTestFailedSinceLastClear | bits::kWarningIndicatorRequested);
  EXPECT_EQ(r.status, 0xAF);
  EXPECT_EQ(r.occurrences, 1u);
  EXPECT_EQ(r.first.cycle, 1u);
  EXPECT_DOUBLE_EQ(r.first.time_s, 2.5);
  EXPECT_DOUBLE_EQ(r.freeze_frame.deflection_m, 0.012);
  EXPECT_DOUBLE_EQ(r.freeze_frame.time_s, 2.5);
  EXPECT_TRUE(r.stored());
  // Held failed: nothing changes, the counter does not run.
  EXPECT_FALSE(m.report(kStuck, TestResult::kFailed, 2.6, frame(0.5)));
  EXPECT_EQ(m.find(kStuck)->occurrences, 1u);
  // A fault without the warning indicator (a worn damper only reports).
  m.report(kWorn, TestResult::kFailed, 3, frame(0));
  EXPECT_EQ(status(m, kWorn), 0x2F);
}

TEST(FaultMemory, HealThenFailAgainCountsAnOccurrenceAndKeepsTheFirstFreezeFrame) {
  FaultMemory m = make_memory();
  m.begin_cycle();
  m.report(kStuck, TestResult::kFailed, 1, frame(0.01));
  hold(m, kStuck, TestResult::kClean, 1.01, 2.2);
  EXPECT_EQ(status(m, kStuck), 0xAE) << "testFailed off after the pass; the rest holds in the cycle";
  m.report(kStuck, TestResult::kFailed, 3, frame(0.02));
  const DtcRecord& r = *m.find(kStuck);
  EXPECT_EQ(r.occurrences, 2u);
  EXPECT_DOUBLE_EQ(r.first.time_s, 1);
  EXPECT_DOUBLE_EQ(r.last.time_s, 3);
  EXPECT_DOUBLE_EQ(r.freeze_frame.deflection_m, 0.01);
}

TEST(FaultMemory, PendingFallsAfterOnePassedCycleConfirmedAgesOut) {
  FaultMemory m = make_memory(/*aging=*/3, /*warning_off=*/2);
  m.begin_cycle();
  m.report(kStuck, TestResult::kFailed, 1, frame(0));
  m.close_cycle();
  EXPECT_EQ(m.find(kStuck)->passed_cycles, 0u) << "a cycle that failed does not age";

  m.begin_cycle();  // cycle 2: the fault is still failed from the last result
  EXPECT_EQ(status(m, kStuck), 0xED) << "this cycle's bits start again";
  hold(m, kStuck, TestResult::kClean, 0, 1.1);
  m.close_cycle();
  EXPECT_EQ(status(m, kStuck) & bits::kPendingDtc, 0) << "pending falls at the end of a passed cycle";
  EXPECT_NE(status(m, kStuck) & bits::kConfirmedDtc, 0);
  EXPECT_NE(status(m, kStuck) & bits::kWarningIndicatorRequested, 0);
  EXPECT_EQ(m.find(kStuck)->passed_cycles, 1u);

  m.begin_cycle();  // cycle 3: not tested at all: no aging
  m.close_cycle();
  EXPECT_EQ(m.find(kStuck)->passed_cycles, 1u);

  m.begin_cycle();  // cycle 4: passed; the indicator goes off
  hold(m, kStuck, TestResult::kClean, 0, 1.1);
  m.close_cycle();
  EXPECT_EQ(status(m, kStuck) & bits::kWarningIndicatorRequested, 0);
  EXPECT_NE(status(m, kStuck) & bits::kConfirmedDtc, 0);

  m.begin_cycle();  // cycle 5: the third passed cycle ages it out
  hold(m, kStuck, TestResult::kClean, 0, 1.1);
  m.close_cycle();
  const DtcRecord& r = *m.find(kStuck);
  EXPECT_EQ(r.status, bits::kTestFailedSinceLastClear);
  EXPECT_EQ(r.occurrences, 0u);
  EXPECT_TRUE(std::isnan(r.freeze_frame.deflection_m));
  EXPECT_TRUE(r.stored()) << "failed since the last clear, until a clear";
}

TEST(FaultMemory, AFailureResetsTheAgingCounter) {
  FaultMemory m = make_memory(/*aging=*/3);
  m.begin_cycle();
  m.report(kStuck, TestResult::kFailed, 1, frame(0));
  for (int cycle = 0; cycle < 2; ++cycle) {
    m.begin_cycle();
    hold(m, kStuck, TestResult::kClean, 0, 1.1);
  }
  m.close_cycle();
  EXPECT_EQ(m.find(kStuck)->passed_cycles, 2u);
  m.begin_cycle();
  m.report(kStuck, TestResult::kFailed, 0.5, frame(0));
  m.close_cycle();
  EXPECT_EQ(m.find(kStuck)->passed_cycles, 0u);
  EXPECT_EQ(m.find(kStuck)->occurrences, 2u);
  EXPECT_NE(status(m, kStuck) & bits::kConfirmedDtc, 0);
}

TEST(FaultMemory, BeginCycleClosesACycleLeftOpenByACrash) {
  FaultMemory m = make_memory(/*aging=*/3);
  m.begin_cycle();
  m.report(kStuck, TestResult::kFailed, 1, frame(0));
  m.begin_cycle();
  hold(m, kStuck, TestResult::kClean, 0, 1.1);
  // No close_cycle(): the service was killed. The next start closes it.
  m.begin_cycle();
  EXPECT_EQ(m.cycle(), 3u);
  EXPECT_EQ(m.find(kStuck)->passed_cycles, 1u);
  EXPECT_EQ(status(m, kStuck) & bits::kPendingDtc, 0);
}

TEST(FaultMemory, ClearOneCodeAllCodesAndUnknownCodes) {
  FaultMemory m = make_memory();
  m.begin_cycle();
  m.report(kStuck, TestResult::kFailed, 1, frame(0));
  m.report(kWorn, TestResult::kFailed, 1, frame(0));

  ClearResult unknown = m.clear(999);
  EXPECT_FALSE(unknown.cleared);
  EXPECT_NE(unknown.reason.find("999"), std::string::npos);
  EXPECT_NE(unknown.reason.find("not one of"), std::string::npos);
  EXPECT_EQ(m.stored_count(), 2u);

  ClearResult one = m.clear(kWorn);
  EXPECT_TRUE(one.cleared);
  ASSERT_EQ(one.codes.size(), 1u);
  EXPECT_EQ(one.codes[0], kWorn);
  EXPECT_EQ(status(m, kWorn), 0x50);
  EXPECT_EQ(m.find(kWorn)->occurrences, 0u);

  ClearResult again = m.clear(kWorn);
  EXPECT_FALSE(again.cleared);
  EXPECT_NE(again.reason.find("not stored"), std::string::npos);

  ClearResult all = m.clear(0);
  EXPECT_TRUE(all.cleared);
  EXPECT_EQ(all.codes, std::vector<std::uint32_t>{kStuck});
  EXPECT_EQ(m.stored_count(), 0u);
  EXPECT_FALSE(m.clear(0).cleared);
  EXPECT_EQ(m.clear(0).reason, "nothing stored");
}

TEST(FaultMemory, AFaultStillPresentAfterAClearIsStoredAgainAsNew) {
  FaultMemory m = make_memory();
  m.begin_cycle();
  m.report(kStuck, TestResult::kFailed, 1, frame(0.01));
  m.clear(kStuck);
  m.report(kStuck, TestResult::kFailed, 2, frame(0.03));
  const DtcRecord& r = *m.find(kStuck);
  EXPECT_EQ(r.status, 0xAF);
  EXPECT_EQ(r.occurrences, 1u);
  EXPECT_DOUBLE_EQ(r.first.time_s, 2);
  EXPECT_DOUBLE_EQ(r.freeze_frame.deflection_m, 0.03);
}

TEST(FaultMemory, RestoreTakesKnownCodesAndDropsOthers) {
  FaultMemory m = make_memory();
  m.begin_cycle();
  m.report(kStuck, TestResult::kFailed, 1, frame(0.01));
  std::vector<DtcRecord> saved = m.records();
  DtcRecord foreign;
  foreign.code = 4242;
  foreign.type = config::SENSOR_STUCK;
  saved.push_back(foreign);
  DtcRecord retyped = saved[1];
  retyped.type = config::SPRING_STIFFNESS_CHANGE;  // same code, another meaning: a changed build
  saved[1] = retyped;

  FaultMemory restored = make_memory();
  const auto n = restored.restore(m.cycle(), m.cycle_open(), saved);
  EXPECT_EQ(n.restored, 1u);
  EXPECT_EQ(n.dropped, 2u);
  EXPECT_EQ(restored.cycle(), 1u);
  EXPECT_TRUE(restored.cycle_open());
  EXPECT_EQ(status(restored, kStuck), 0xAF);
  EXPECT_EQ(status(restored, kWorn), 0x50);
  restored.begin_cycle();  // closes cycle 1 (it failed) and opens 2
  EXPECT_EQ(restored.cycle(), 2u);
  EXPECT_EQ(status(restored, kStuck), 0xED);
}

TEST(FaultMemory, StatusNamesFollowTheStandard) {
  EXPECT_EQ(dtc_status_names(0), "");
  EXPECT_EQ(dtc_status_names(0x50), "testNotCompletedSinceLastClear|testNotCompletedThisOperationCycle");
  EXPECT_EQ(dtc_status_names(0x09), "testFailed|confirmedDTC");
  EXPECT_EQ(dtc_status_names(0x80), "warningIndicatorRequested");
}

class FaultMemoryFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("fault_memory_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

TEST_F(FaultMemoryFileTest, RoundTripKeepsRecordsAndClosesTheOpenCycle) {
  FaultMemory m = make_memory();
  m.begin_cycle();
  m.report(kStuck, TestResult::kFailed, 4.25, frame(0.0125));
  std::string why;
  ASSERT_TRUE(save_fault_memory(m, "corner-FL", path("FL.faults"), why)) << why;

  FaultMemory back = make_memory();
  bool missing = true;
  std::size_t dropped = 99;
  ASSERT_TRUE(load_fault_memory(back, "corner-FL", path("FL.faults"), why, missing, dropped)) << why;
  EXPECT_FALSE(missing);
  EXPECT_EQ(dropped, 0u);
  EXPECT_EQ(back.cycle(), 2u) << "the saved cycle was open: closed, and the next one begun";
  EXPECT_TRUE(back.cycle_open());
  const DtcRecord& r = *back.find(kStuck);
  EXPECT_EQ(r.status, 0xED);
  EXPECT_EQ(r.occurrences, 1u);
  EXPECT_EQ(r.first.cycle, 1u);
  EXPECT_DOUBLE_EQ(r.first.time_s, 4.25);
  EXPECT_DOUBLE_EQ(r.freeze_frame.deflection_m, 0.0125);
  EXPECT_DOUBLE_EQ(r.freeze_frame.damping_command_nspm, 1500);
  EXPECT_TRUE(std::isnan(r.freeze_frame.vehicle_speed_mps)) << "unknown stays unknown";
  EXPECT_EQ(back.find(kWorn)->status, 0x50);
}

TEST_F(FaultMemoryFileTest, MissingCorruptAndForeignFilesStartEmptyWithTheReason) {
  FaultMemory fresh = make_memory();
  std::string why;
  bool missing = false;
  std::size_t dropped = 0;
  EXPECT_FALSE(load_fault_memory(fresh, "corner-FL", path("none"), why, missing, dropped));
  EXPECT_TRUE(missing);
  EXPECT_NE(why.find("no fault memory"), std::string::npos) << why;
  EXPECT_EQ(fresh.cycle(), 1u) << "a first start still begins a cycle";

  std::ofstream(path("garbage")) << "\x08\xff\xff not a protobuf";
  FaultMemory corrupt = make_memory();
  EXPECT_FALSE(load_fault_memory(corrupt, "corner-FL", path("garbage"), why, missing, dropped));
  EXPECT_FALSE(missing);
  EXPECT_NE(why.find("not a fault memory"), std::string::npos) << why;
  EXPECT_EQ(corrupt.stored_count(), 0u);
  EXPECT_TRUE(corrupt.cycle_open());

  FaultMemory rr = make_memory();
  rr.begin_cycle();
  rr.report(kStuck, TestResult::kFailed, 1, frame(0));
  ASSERT_TRUE(save_fault_memory(rr, "corner-RR", path("RR.faults"), why)) << why;
  FaultMemory fl = make_memory();
  EXPECT_FALSE(load_fault_memory(fl, "corner-FL", path("RR.faults"), why, missing, dropped));
  EXPECT_NE(why.find("corner-RR"), std::string::npos) << why;
  EXPECT_EQ(fl.stored_count(), 0u);

  std::filesystem::create_directories(path("a_folder"));
  FaultMemory folder = make_memory();
  EXPECT_FALSE(load_fault_memory(folder, "corner-FL", path("a_folder"), why, missing, dropped));
  EXPECT_NE(why.find("directory"), std::string::npos) << why;
}

}  // namespace
}  // namespace suspension::diagnosis
