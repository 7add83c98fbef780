#pragma once
// Taking a reader's samples against a node's own mutex.
//
// A delivering thread holds its reader's lock while it waits for the node's
// mutex, and Fast DDS 2.9's take_next_sample waits for a reader's lock
// without a bound (the bounded waits are HAVE_STRICT_REALTIME only). So a
// thread that holds the node's mutex may take only from the reader whose
// delivering thread it is (DrainLock::kHeld). Any other thread takes with
// the mutex free and processes what it took under it after
// (kTakeThenLock): the order a delivering thread takes the two locks in.
// Holding the mutex there deadlocked a restarted supervisor at its start
// (docs/dds.md).

#include "dds/reader.h"

#include <mutex>
#include <utility>
#include <vector>

namespace suspension::node {

enum class DrainLock { kHeld, kTakeThenLock };

// Takes every sample waiting in `reader` and hands it to `visit`. With
// kTakeThenLock, nothing is handed on once `closing` is set (read under the
// mutex).
template <typename T, typename Reader, typename Visit>
void drain(Reader& reader, DrainLock lock, std::mutex& mutex, const bool& closing, Visit&& visit) {
  if (lock == DrainLock::kHeld) {
    reader.take(visit);
    return;
  }
  std::vector<std::pair<T, dds::SampleMeta>> taken;
  reader.take([&](const T& sample, const dds::SampleMeta& meta) { taken.emplace_back(sample, meta); });
  if (taken.empty()) return;
  std::lock_guard guard(mutex);
  if (closing) return;
  for (const auto& [sample, meta] : taken) visit(sample, meta);
}

}  // namespace suspension::node
