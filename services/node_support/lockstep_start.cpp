#include "node_support/lockstep_start.h"

#include "log/logging.h"

#include <thread>

namespace suspension::node {

bool await_matched_readers(const std::vector<ReadersToMatch>& writers, std::chrono::milliseconds timeout,
                           const std::string& who) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto missing = [&] {
    std::string list;
    for (const auto& w : writers) {
      const int have = w.matched();
      if (have < w.needed) list += " " + w.what + " " + std::to_string(have) + "/" + std::to_string(w.needed);
    }
    return list;
  };
  for (std::string m = missing(); !m.empty(); m = missing()) {
    if (clock::now() - start > timeout) {
      spdlog::warn("{}: lockstep start without every reader after {} ms, missing:{}", who, timeout.count(), m);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto waited = std::chrono::duration_cast<std::chrono::milliseconds>(clock::now() - start);
  if (waited.count() > 0) spdlog::info("{}: every reader matched after {} ms more", who, waited.count());
  return true;
}

}  // namespace suspension::node
