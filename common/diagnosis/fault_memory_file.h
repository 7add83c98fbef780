#pragma once
// A fault memory on disk (idl/proto/suspension/fault_memory.proto): written
// atomically like the estimator snapshots (files/atomic_file.h), read back
// with every problem reported: a missing file is a first start, a corrupt
// one, another service's or another format is refused with the reason and
// the service starts from an empty memory, never blind.

#include "diagnosis/fault_memory.h"

#include <string>

namespace suspension::diagnosis {

bool save_fault_memory(const FaultMemory& memory, const std::string& service, const std::string& path,
                       std::string& why);
// The file's bytes, for a caller that writes them outside its lock
// (files::replace_file).
std::string fault_memory_bytes(const FaultMemory& memory, const std::string& service);

// Restores into `memory` and opens its next operation cycle (closing one a
// crash left open). False with the reason when nothing was restored
// (`missing`: there was no file); then `memory` only begins a cycle.
// `dropped` counts saved records this build does not support.
bool load_fault_memory(FaultMemory& memory, const std::string& service, const std::string& path, std::string& why,
                       bool& missing, std::size_t& dropped);

}  // namespace suspension::diagnosis
