#pragma once
// What a service does with its fault memory (common/diagnosis/fault_memory.h)
// besides keeping it: restore it at start, write it when it changed and at
// the stop, and answer clear requests from the bus. Shared by the corner
// and the supervisor nodes.

#include "dds/reader.h"
#include "diagnosis/fault_clear.h"
#include "diagnosis/fault_memory.h"

#include "suspension_dds/FaultClear.h"

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace suspension::node {

class FaultMemoryStore {
 public:
  // `path` empty: the memory lives only while the service runs. `service`
  // names the file's owner ("corner-FL", "supervisor"): a file of another
  // service is refused.
  FaultMemoryStore(std::string path, std::string service);

  // Restores into `memory` and opens the next operation cycle; every
  // problem is logged and the memory starts empty (never blind).
  void restore(diagnosis::FaultMemory& memory);
  // The memory changed: every fault that failed, was confirmed, passed or
  // left the memory since the last call is logged (one line each: warning
  // when confirmed, error when it also requests the warning indicator,
  // info when it passed or left), and the bytes are taken now (under the
  // caller's lock).
  void changed(const diagnosis::FaultMemory& memory);
  // Writes what changed() took, if anything (outside the caller's lock:
  // fsync can take milliseconds).
  void flush();

 private:
  void log_changes(const diagnosis::FaultMemory& memory);

  std::string path_, service_;
  std::map<std::uint32_t, std::uint8_t> logged_status_;  // per stored code
  std::mutex mutex_;                                     // pending_ and dirty_
  std::string pending_;
  bool dirty_ = false;
};

// One clear request from the wire, for the service named `responder` (a
// corner id or "supervisor"): nothing if it is not addressed to it or is
// refused (counted in `refused`, logged); else `clear` (the core's) is
// applied, logged with who asked, and the reply returned.
std::optional<diagnosis::ClearReply> answer_clear_request(
    const FaultClearRequest& request, const dds::SampleMeta& meta, const std::string& responder,
    const std::function<diagnosis::ClearResult(std::uint32_t code)>& clear, std::uint64_t& refused);

}  // namespace suspension::node
