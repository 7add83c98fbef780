#include "node_support/lockstep_start.h"

#include "log/logging.h"

#include <utility>

namespace suspension::node {

LockstepStart::LockstepStart(std::vector<ReadersToMatch> writers, std::chrono::milliseconds timeout, std::string who)
    : writers_(std::move(writers)), timeout_(timeout), who_(std::move(who)) {}

std::string LockstepStart::counts(bool only_missing) const {
  std::string list;
  for (const auto& w : writers_) {
    const int have = w.matched();
    if (only_missing && have >= w.needed) continue;
    list += " " + w.what + " " + std::to_string(have) + "/" + std::to_string(w.needed);
  }
  return list;
}

std::string LockstepStart::missing() const {
  return counts(true);
}

bool LockstepStart::ready(Clock::time_point now) {
  if (open_) return true;
  if (!first_asked_) first_asked_ = now;
  const auto waited = std::chrono::duration_cast<std::chrono::milliseconds>(now - *first_asked_);
  const std::string still_missing = missing();
  if (still_missing.empty()) {
    // The counts, not only "matched": a writer with more readers than it
    // needs (a recorder, a monitor) may open before the one that matters.
    spdlog::info("{}: every reader matched after {} ms more:{}", who_, waited.count(), counts(false));
    open_ = true;
  } else if (waited > timeout_) {
    spdlog::warn("{}: lockstep start without every reader after {} ms, missing:{}", who_, timeout_.count(),
                 still_missing);
    open_ = true;
  }
  return open_;
}

}  // namespace suspension::node
