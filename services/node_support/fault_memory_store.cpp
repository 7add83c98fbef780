#include "node_support/fault_memory_store.h"

#include "diagnosis/fault_memory_file.h"
#include "files/atomic_file.h"
#include "messages/messages.h"
#include "node_support/node_options.h"

#include <spdlog/spdlog.h>

namespace suspension::node {

FaultMemoryStore::FaultMemoryStore(std::string path, std::string service)
    : path_(std::move(path)), service_(std::move(service)) {}

void FaultMemoryStore::restore(diagnosis::FaultMemory& memory) {
  if (path_.empty()) {
    memory.begin_cycle();
    spdlog::info("{}: fault memory kept only while running (no file given)", service_);
    return;
  }
  std::string why;
  bool missing = false;
  std::size_t dropped = 0;
  if (!diagnosis::load_fault_memory(memory, service_, path_, why, missing, dropped)) {
    if (missing) {
      spdlog::info("{}: no fault memory at '{}' yet: starting an empty one", service_, path_);
    } else {
      spdlog::error("{}: fault memory '{}' ignored: {}; starting an empty one", service_, path_, why);
    }
  } else {
    spdlog::info("{}: fault memory restored from '{}': operation cycle {}, {} stored codes{}", service_, path_,
                 memory.cycle(), memory.stored_count(),
                 dropped > 0 ? fmt::format(" ({} records this build does not know dropped)", dropped) : std::string());
    for (const auto& r : memory.records()) {
      if (!r.stored()) continue;
      logged_status_[r.code] = r.status;
      spdlog::warn("{}: stored fault {} {}: status 0x{:02X} ({}), {} occurrences, last in cycle {}", service_, r.code,
                   config::FaultType_Name(r.type), r.status, diagnosis::dtc_status_names(r.status), r.occurrences,
                   r.last.cycle);
    }
  }
  changed(memory);  // the new cycle's bits
}

void FaultMemoryStore::log_changes(const diagnosis::FaultMemory& memory) {
  namespace bit = diagnosis::dtc_status;
  for (auto it = logged_status_.begin(); it != logged_status_.end();) {
    const diagnosis::DtcRecord* r = memory.find(it->first);
    if (r == nullptr || !r->stored()) {
      spdlog::info("{}: fault {} no longer stored (cleared or aged out)", service_, it->first);
      it = logged_status_.erase(it);
    } else {
      ++it;
    }
  }
  for (const auto& r : memory.records()) {
    if (!r.stored()) continue;
    const auto [it, fresh] = logged_status_.try_emplace(r.code, std::uint8_t{0});
    const std::uint8_t before = fresh ? std::uint8_t{0} : it->second;
    it->second = r.status;
    const bool failed_now = (r.status & bit::kTestFailed) != 0;
    const bool failed_before = (before & bit::kTestFailed) != 0;
    // Failed again, or for the first time in this cycle (a fault restored
    // from the last cycle keeps testFailed until it passes).
    const bool this_cycle_now = (r.status & bit::kTestFailedThisOperationCycle) != 0;
    const bool this_cycle_before = (before & bit::kTestFailedThisOperationCycle) != 0;
    if (failed_now && (!failed_before || (this_cycle_now && !this_cycle_before))) {
      const auto level = (r.status & bit::kWarningIndicatorRequested) != 0 ? spdlog::level::err : spdlog::level::warn;
      spdlog::log(level, "{}: fault {} {} confirmed at {:.3f} s of cycle {}: status 0x{:02X} ({}), occurrence {}",
                  service_, r.code, config::FaultType_Name(r.type), r.last.time_s, r.last.cycle, r.status,
                  diagnosis::dtc_status_names(r.status), r.occurrences);
    } else if (!failed_now && failed_before) {
      spdlog::info("{}: fault {} {} passed: status 0x{:02X} ({})", service_, r.code, config::FaultType_Name(r.type),
                   r.status, diagnosis::dtc_status_names(r.status));
    }
  }
}

void FaultMemoryStore::changed(const diagnosis::FaultMemory& memory) {
  log_changes(memory);
  if (path_.empty()) return;
  std::string bytes = diagnosis::fault_memory_bytes(memory, service_);
  std::lock_guard lock(mutex_);
  pending_ = std::move(bytes);
  dirty_ = true;
}

void FaultMemoryStore::flush() {
  std::string bytes;
  {
    std::lock_guard lock(mutex_);
    if (!dirty_) return;
    dirty_ = false;
    bytes.swap(pending_);
  }
  std::string why;
  if (!files::replace_file(path_, bytes, why)) spdlog::error("{}: fault memory not saved: {}", service_, why);
}

std::optional<diagnosis::ClearReply> answer_clear_request(
    const FaultClearRequest& wire, const dds::SampleMeta& meta, const std::string& responder,
    const std::function<diagnosis::ClearResult(std::uint32_t code)>& clear, std::uint64_t& refused) {
  diagnosis::ClearRequest request;
  std::string why;
  if (!messages::from_wire(wire, request, why)) {
    if (worth_logging(++refused)) {
      spdlog::warn("{}: FaultClearRequest refused: {} (writer {}; {} so far)", responder, why,
                   dds::writer_name(dds::writer_id(meta.writer)), refused);
    }
    return std::nullopt;
  }
  if (!diagnosis::addressed_to(request, responder)) return std::nullopt;
  diagnosis::ClearResult result = clear(request.code);
  if (result.cleared) {
    std::string codes;
    for (const auto c : result.codes) codes += (codes.empty() ? "" : ", ") + std::to_string(c);
    spdlog::warn("{}: fault memory cleared at the request of '{}' (request {}, writer {}): codes {}", responder,
                 request.requester, request.request_id, dds::writer_name(dds::writer_id(meta.writer)), codes);
  } else {
    spdlog::info("{}: clear request {} of '{}' for code {}: nothing cleared: {}", responder, request.request_id,
                 request.requester, request.code, result.reason);
  }
  return diagnosis::answer(request, responder, std::move(result));
}

}  // namespace suspension::node
