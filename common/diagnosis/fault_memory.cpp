#include "diagnosis/fault_memory.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace suspension::diagnosis {

std::string dtc_status_names(std::uint8_t status) {
  static constexpr std::array<const char*, 8> kNames = {"testFailed",
                                                        "testFailedThisOperationCycle",
                                                        "pendingDTC",
                                                        "confirmedDTC",
                                                        "testNotCompletedSinceLastClear",
                                                        "testFailedSinceLastClear",
                                                        "testNotCompletedThisOperationCycle",
                                                        "warningIndicatorRequested"};
  std::string out;
  for (std::size_t bit = 0; bit < kNames.size(); ++bit) {
    if ((status & (1u << bit)) == 0) continue;
    if (!out.empty()) out += '|';
    out += kNames[bit];
  }
  return out;
}

FaultMemoryParams fault_memory_params(const config::DiagnosisConfig& config) {
  FaultMemoryParams p;
  p.pass_delay_s = config.heal_time_s();
  p.aging_cycles = config.fault_memory_aging_cycles();
  p.warning_off_cycles = config.warning_off_cycles();
  return p;
}

FaultMemory::FaultMemory(const FaultMemoryParams& params, const std::vector<Supported>& supported) : params_(params) {
  records_.reserve(supported.size());
  warning_indicator_.reserve(supported.size());
  clean_since_s_.assign(supported.size(), std::nan(""));
  for (const auto& s : supported) {
    DtcRecord r;
    r.code = s.code;
    r.type = s.type;
    records_.push_back(r);
    warning_indicator_.push_back(s.warning_indicator);
  }
}

DtcRecord* FaultMemory::slot(std::uint32_t code) {
  for (auto& r : records_) {
    if (r.code == code) return &r;
  }
  return nullptr;
}

const DtcRecord* FaultMemory::find(std::uint32_t code) const {
  for (const auto& r : records_) {
    if (r.code == code) return &r;
  }
  return nullptr;
}

std::size_t FaultMemory::stored_count() const {
  return static_cast<std::size_t>(
      std::count_if(records_.begin(), records_.end(), [](const DtcRecord& r) { return r.stored(); }));
}

void FaultMemory::begin_cycle() {
  if (cycle_open_) close_cycle();
  ++cycle_;
  cycle_open_ = true;
  std::fill(clean_since_s_.begin(), clean_since_s_.end(), std::nan(""));
  for (auto& r : records_) {
    r.status = static_cast<std::uint8_t>(r.status & ~dtc_status::kTestFailedThisOperationCycle);
    r.status |= dtc_status::kTestNotCompletedThisOperationCycle;
  }
}

void FaultMemory::close_cycle() {
  if (!cycle_open_) return;
  cycle_open_ = false;
  for (std::size_t i = 0; i < records_.size(); ++i) {
    auto& r = records_[i];
    const bool completed = (r.status & dtc_status::kTestNotCompletedThisOperationCycle) == 0;
    const bool failed = (r.status & dtc_status::kTestFailedThisOperationCycle) != 0;
    if (failed) {
      r.passed_cycles = 0;
      continue;
    }
    if (!completed) continue;  // nothing learned this cycle: no aging
    // A cycle that tested and passed.
    r.status = static_cast<std::uint8_t>(r.status & ~dtc_status::kPendingDtc);
    if ((r.status & (dtc_status::kConfirmedDtc | dtc_status::kWarningIndicatorRequested)) == 0) continue;
    ++r.passed_cycles;
    if (r.passed_cycles >= params_.warning_off_cycles) {
      r.status = static_cast<std::uint8_t>(r.status & ~dtc_status::kWarningIndicatorRequested);
    }
    if (r.passed_cycles >= params_.aging_cycles) {
      // Aged out: the code is no longer confirmed and its record (counter,
      // occurrences, freeze frame) goes; that it failed since the clear stays.
      r.status = static_cast<std::uint8_t>(r.status & ~dtc_status::kConfirmedDtc);
      r.occurrences = 0;
      r.first = r.last = Occurrence{};
      r.freeze_frame = FreezeFrame{};
      r.passed_cycles = 0;
    }
  }
}

bool FaultMemory::report(std::uint32_t code, TestResult result, double t_s, const FreezeFrame& frame) {
  DtcRecord* r = slot(code);
  if (r == nullptr) return false;
  const std::size_t index = static_cast<std::size_t>(r - records_.data());
  double& clean_since = clean_since_s_[index];
  if (result != TestResult::kClean) clean_since = std::nan("");
  bool passed = false;
  if (result == TestResult::kClean) {
    if (std::isnan(clean_since)) clean_since = t_s;
    passed = t_s - clean_since >= params_.pass_delay_s - 1e-12;
  }
  const bool failed = result == TestResult::kFailed;
  if (!failed && !passed) return false;
  const std::uint8_t before = r->status;
  const std::uint32_t occurrences_before = r->occurrences;
  r->status = static_cast<std::uint8_t>(
      r->status & ~(dtc_status::kTestNotCompletedSinceLastClear | dtc_status::kTestNotCompletedThisOperationCycle));
  if (failed) {
    const bool new_failure = (r->status & dtc_status::kTestFailed) == 0;
    const bool first_since_clear = r->occurrences == 0;
    r->status |= dtc_status::kTestFailed | dtc_status::kTestFailedThisOperationCycle | dtc_status::kPendingDtc |
                 dtc_status::kConfirmedDtc | dtc_status::kTestFailedSinceLastClear;
    if (warning_indicator_[index]) r->status |= dtc_status::kWarningIndicatorRequested;
    r->passed_cycles = 0;
    if (new_failure) {
      ++r->occurrences;
      r->last = Occurrence{cycle_, t_s};
      if (first_since_clear) {
        r->first = r->last;
        r->freeze_frame = frame;
        r->freeze_frame.time_s = t_s;
      }
    }
  } else {
    r->status = static_cast<std::uint8_t>(r->status & ~dtc_status::kTestFailed);
  }
  return r->status != before || r->occurrences != occurrences_before;
}

ClearResult FaultMemory::clear(std::uint32_t code) {
  ClearResult result;
  const auto clear_record = [&](DtcRecord& r) {
    if (r.stored()) result.codes.push_back(r.code);
    const std::uint32_t c = r.code;
    const config::FaultType type = r.type;
    r = DtcRecord{};
    r.code = c;
    r.type = type;
    r.status = dtc_status::kAfterClear;
    clean_since_s_[static_cast<std::size_t>(&r - records_.data())] = std::nan("");
  };
  if (code == 0) {
    for (auto& r : records_) clear_record(r);
    result.cleared = !result.codes.empty();
    if (!result.cleared) result.reason = "nothing stored";
    return result;
  }
  DtcRecord* r = slot(code);
  if (r == nullptr) {
    result.reason = "code " + std::to_string(code) + " is not one of this service's";
    return result;
  }
  const bool held = r->stored();
  clear_record(*r);
  result.cleared = held;
  if (!held) result.reason = "code " + std::to_string(code) + " is not stored";
  return result;
}

FaultMemory::Restored FaultMemory::restore(std::uint32_t cycle, bool cycle_open, const std::vector<DtcRecord>& saved) {
  Restored out;
  for (const auto& s : saved) {
    DtcRecord* r = slot(s.code);
    if (r == nullptr || r->type != s.type) {
      ++out.dropped;
      continue;
    }
    *r = s;
    ++out.restored;
  }
  cycle_ = cycle;
  cycle_open_ = cycle_open;
  return out;
}

}  // namespace suspension::diagnosis
