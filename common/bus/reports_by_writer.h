#pragma once
// A service's reports (a corner's CornerFault), kept per writer until the
// receiver knows which participant is the service's own.
//
// Only the participant whose stream the receiver follows (WriterFollower:
// a corner's CornerState writer) speaks for the service. A restarted
// corner publishes its first report (its restored fault memory, counter 0)
// before its new CornerState has taken over from the old one, which stays
// followed until it has been silent long enough. Refused then, that report
// was gone for good (transient-local samples are not sent twice): measured
// at 1 of 10 restarts in a real-time run (tools/restart-soak). Kept apart
// here instead, it counts once its participant is followed.
//
// Bounded: a few writers, a few reports each. A flood of other writers
// evicts the oldest writer that is not the followed participant's, never
// the followed one (forged high counters once pushed the real reports
// out, issue 22). No DDS: tested directly.

#include "bus/writer_follower.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace suspension::bus {

template <typename Report>
class ReportsByWriter {
 public:
  static constexpr std::size_t kWriters = 4;    // the corner, its restarts, anyone else
  static constexpr std::size_t kPerWriter = 8;  // by counter, the newest kept

  // A report from `writer`. `owner` is who the receiver follows for the
  // service now; its participant's writer is never evicted.
  void keep(const WriterId& writer, std::uint64_t counter, const Report& report, const WriterFollower& owner) {
    auto it = std::find_if(writers_.begin(), writers_.end(), [&](const Entry& e) { return e.writer == writer; });
    if (it == writers_.end()) {
      if (writers_.size() >= kWriters) {
        // The oldest that does not speak for the service goes.
        const auto evict = std::find_if(writers_.begin(), writers_.end(), [&](const Entry& e) {
          return !(owner.following() && same_participant(e.writer, owner.followed()));
        });
        if (evict == writers_.end()) return;  // every one is the owner's: nothing of another may push in
        writers_.erase(evict);
      }
      writers_.push_back({writer, {}});
      it = writers_.end() - 1;
    }
    it->by_counter[counter] = report;
    while (it->by_counter.size() > kPerWriter) it->by_counter.erase(it->by_counter.begin());
  }

  // The reports of the participant `owner` follows (by counter), or null
  // while nobody is followed or it has reported nothing.
  const std::map<std::uint64_t, Report>* of_owner(const WriterFollower& owner) const {
    const auto it = owner_entry(*this, owner);
    return it != writers_.end() ? &it->by_counter : nullptr;
  }

  // For a receiver that passes each report on once (the vehicle): the
  // reports of the participant `owner` follows, taken out (by counter, with
  // the writer they came from), and nothing kept of it any more. Empty
  // while nobody is followed or it has reported nothing here.
  struct Taken {
    WriterId writer{};
    std::map<std::uint64_t, Report> by_counter;
  };
  Taken take_of_owner(const WriterFollower& owner) {
    Taken out;
    const auto it = owner_entry(*this, owner);
    if (it == writers_.end()) return out;
    out.writer = it->writer;
    out.by_counter = std::move(it->by_counter);
    writers_.erase(it);
    return out;
  }

  std::size_t writers() const { return writers_.size(); }

 private:
  struct Entry {
    WriterId writer{};
    std::map<std::uint64_t, Report> by_counter;
  };
  // The entry of the participant `owner` follows; end() while nobody is
  // followed or it has reported nothing here. One lookup for both the
  // const and the mutable caller (`self` is *this).
  template <typename Self>
  static auto owner_entry(Self& self, const WriterFollower& owner) {
    if (!owner.following()) return self.writers_.end();
    return std::find_if(self.writers_.begin(), self.writers_.end(),
                        [&](const Entry& e) { return same_participant(e.writer, owner.followed()); });
  }
  std::vector<Entry> writers_;
};

}  // namespace suspension::bus
