#include "supervisor/node/supervisor_node.h"

#include "files/message_file.h"

#include "config/vehicle_config.h"
#include "interfaces/corner_exchange.h"
#include "messages/messages.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <thread>
#include <utility>

namespace suspension::supervisor {
namespace {

constexpr std::size_t kRing = 64;

}  // namespace

SupervisorNode::SupervisorNode(const config::VehicleConfig& vehicle, dds::Participant& participant,
                               SupervisorNodeOptions options)
    : vehicle_(vehicle),
      options_(std::move(options)),
      core_(vehicle),
      memory_store_(options_.fault_memory_path, "supervisor"),
      period_ns_(std::llround(1e9 / vehicle.sample_rate_hz())),
      supervisor_every_(config::samples_per_period(vehicle.sample_rate_hz(), vehicle.dds().supervisor_rate_hz())),
      motion_every_(config::samples_per_period(vehicle.sample_rate_hz(), vehicle.dds().vehicle_motion_rate_hz())),
      state_every_(config::samples_per_period(vehicle.sample_rate_hz(), vehicle.dds().corner_state_rate_hz())),
      lost_flags_(static_cast<std::size_t>(vehicle.corner_size())),
      samples_(participant, dds::Topic<SensorSample>::name,
               dds::Topic<SensorSample>::qos(node::topic_timing(vehicle, options_.clock)).with_depth(32),
               dds::ReaderEvents<SensorSample>::waking([this] {
                 wake(samples_ready_);
               }).with_refusals(node::refusal_log("supervisor")),
               "*"),
      motion_(participant, dds::Topic<VehicleMotion>::name,
              dds::Topic<VehicleMotion>::qos(node::topic_timing(vehicle, options_.clock)),
              dds::ReaderEvents<VehicleMotion>::waking([this] { wake(motion_ready_); })),
      states_(
          participant, dds::Topic<CornerState>::name,
          dds::Topic<CornerState>::qos(node::topic_timing(vehicle, options_.clock)),
          dds::ReaderEvents<CornerState>::waking([this] { wake(states_ready_); },
                                                 [this](const CornerState& key, std::uint32_t) {
                                                   const int i = corner_of(key.corner_id().to_string());
                                                   if (i >= 0)
                                                     lost_flags_[static_cast<std::size_t>(i)].fetch_or(kLostByDeadline);
                                                 })
              .with_refusals(node::refusal_log("supervisor")),
          "*"),
      faults_(participant, dds::Topic<CornerFault>::name,
              dds::Topic<CornerFault>::qos(node::topic_timing(vehicle, options_.clock)),
              dds::ReaderEvents<CornerFault>::waking([this] {
                wake(faults_ready_);
              }).with_refusals(node::refusal_log("supervisor")),
              "*"),
      dampers_(participant, dds::Topic<DamperCommand>::name,
               dds::Topic<DamperCommand>::qos(node::topic_timing(vehicle, options_.clock)).with_depth(32),
               dds::ReaderEvents<DamperCommand>::waking([this] {
                 wake(dampers_ready_);
               }).with_refusals(node::refusal_log("supervisor")),
               "*"),
      body_(participant, dds::Topic<BodyMotion>::name,
            dds::Topic<BodyMotion>::qos(node::topic_timing(vehicle, options_.clock))),
      health_(participant, dds::Topic<VehicleFaultState>::name,
              dds::Topic<VehicleFaultState>::qos(node::topic_timing(vehicle, options_.clock))),
      clear_replies_(participant, dds::Topic<FaultClearReply>::name,
                     dds::Topic<FaultClearReply>::qos(node::topic_timing(vehicle, options_.clock))),
      clear_requests_(
          participant, dds::Topic<FaultClearRequest>::name,
          dds::Topic<FaultClearRequest>::qos(node::topic_timing(vehicle, options_.clock)),
          dds::ReaderEvents<FaultClearRequest>::delivering(
              [this](const FaultClearRequest& r, const dds::SampleMeta& meta) { on_clear_request(r, meta); })) {
  const auto n = static_cast<std::size_t>(vehicle.corner_size());
  for (const auto& c : vehicle.corner()) corner_ids_.push_back(c.id());
  rows_.resize(kRing);
  for (auto& row : rows_) {
    row.accel.assign(n, std::nan(""));
    row.deflection.assign(n, std::nan(""));
    row.have.assign(n, false);
  }
  waiting_states_.resize(n);
  fault_reports_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    sample_streams_.push_back(node::followed_stream(vehicle, period_ns_));
    state_writers_.emplace_back(node::writer_takeover_ns(vehicle));
    damper_writers_.emplace_back(node::writer_takeover_ns(vehicle));
  }
  fed_.resize(n);
  damping_.assign(n, {});
  damping_scratch_.assign(n, std::nan(""));
  damping_passed_.assign(n, 0);
  lost_scratch_ = std::make_unique<bool[]>(n);
  logged_alive_.assign(n, true);
  for (auto& flag : lost_flags_) flag.store(0);
  lost_reasons_logged_.assign(n, 0);
  // One writer per corner, in the corner's partition (its process takes
  // only its own).
  for (const auto& id : corner_ids_) {
    commands_.push_back(std::make_unique<dds::TopicWriter<SupervisorCommand>>(
        participant, dds::Topic<SupervisorCommand>::name,
        dds::Topic<SupervisorCommand>::qos(node::topic_timing(vehicle, options_.clock)), dds::WriterEvents{}, id));
  }
  memory_store_.restore(core_.fault_memory_to_restore());
  restore_snapshot();
  last_snapshot_ = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(mutex_);
    started_ = true;
  }
  // What came before the start waited in its readers (pump() returned),
  // and a reader is drained when its own data comes: a stream's next
  // sample takes the earlier ones along, but a corner's first CornerFault
  // (its report at start, transient-local) may be the only one for the
  // whole drive. Left in the reader, a lockstep supervisor waited for that
  // report with every CornerState: it fed none, took every corner for lost
  // at 0.21 s and crawled at one row per wait (3 of 7 fresh-clone CIs; a
  // full local run said "CornerState writers matched 4, states taken 40"):
  // the readers matched before this constructor had finished, on a loaded
  // host. Taken here once, from this thread, with mutex_ free while each
  // reader is taken (node_support/drain.h says why). A sample its delivering
  // thread took in between is processed first; ours is then refused as old,
  // and counted.
  drain_faults(Lock::kTakeThenLock);
  drain_states(Lock::kTakeThenLock);
  drain_motion(Lock::kTakeThenLock);
  drain_dampers(Lock::kTakeThenLock);
  drain_samples(Lock::kTakeThenLock);
  std::lock_guard lock(mutex_);
  feed_reports();
}

void SupervisorNode::restore_snapshot() {
  if (options_.snapshot_path.empty()) return;
  SupervisorSnapshot snapshot;
  std::string why;
  bool missing = false;
  if (!files::load_message(options_.snapshot_path, "supervisor snapshot", snapshot, why, &missing)) {
    if (missing) {
      spdlog::info("supervisor: {}; learning the vehicle's references", why);
    } else {
      spdlog::error("supervisor: {}; ignored, learning the vehicle's references", why);
    }
    return;
  }
  std::lock_guard lock(mutex_);
  const auto restored = core_.restore(snapshot);
  logged_relearns_ = core_.vehicle_parity().relearns();  // those of earlier cycles
  const auto say = [&](const char* what, bool ok, const std::string& reason) {
    if (ok) {
      spdlog::info("supervisor: {} references restored from '{}': testing at full sensitivity", what,
                   options_.snapshot_path);
    } else {
      spdlog::warn("supervisor: {} references of '{}' not restored: {}; learning them again", what,
                   options_.snapshot_path, reason);
    }
  };
  say("force balance", restored.force_balance, restored.force_balance_why);
  say("accelerometer check", restored.accel_consistency, restored.accel_consistency_why);
}

void SupervisorNode::save_snapshot() {
  if (options_.snapshot_path.empty()) return;
  SupervisorSnapshot snapshot;
  {
    std::lock_guard lock(mutex_);
    snapshot = core_.snapshot(static_cast<double>(last_tick_ns_) * 1e-9);
  }
  // Off the sample path: the readers' threads do not wait for the disk.
  std::string why;
  if (!files::save_message(snapshot, options_.snapshot_path, why)) {
    spdlog::warn("supervisor: snapshot not saved: {}", why);
  }
}

SupervisorNode::~SupervisorNode() {
  std::lock_guard lock(mutex_);
  closing_ = true;
}

int SupervisorNode::corner_of(const std::string& id) const {
  for (std::size_t i = 0; i < corner_ids_.size(); ++i) {
    if (corner_ids_[i] == id) return static_cast<int>(i);
  }
  return -1;
}

void SupervisorNode::on_participant(const std::string& name, bool alive) {
  const std::string prefix = "suspension-corner-";
  if (alive || name.rfind(prefix, 0) != 0) return;
  const int i = corner_of(name.substr(prefix.size()));
  if (i < 0) return;
  lost_flags_[static_cast<std::size_t>(i)].fetch_or(kLostByParticipant);
}

void SupervisorNode::wake(std::atomic<bool>& ready) {
  // Processed on the delivering thread (see corner_node.cpp).
  pump(&ready);
}

void SupervisorNode::pump(const std::atomic<bool>* source) {
  std::lock_guard lock(mutex_);
  if (closing_ || !started_) return;  // data that came early waits in its reader
  drain_inputs(source);
  if (options_.clock == node::Clock::kRealtime) {
    bool any_lost = false;
    for (std::size_t i = 0; i < lost_flags_.size(); ++i) {
      const unsigned why = lost_flags_[i].exchange(0);
      if (why == 0) continue;
      core_.mark_corner_lost(static_cast<int>(i));
      // Each way of noticing says so once per absence: which one fired, and
      // when, is what shows each works on its own (Fast DDS 2.9 does not
      // report a lost writer to a reader that has several: the per-instance
      // deadline and the participant lease stand in for it).
      const unsigned fresh = why & ~lost_reasons_logged_[i];
      if (fresh & kLostByDeadline) {
        spdlog::warn("supervisor: corner {}: CornerState deadline missed (no state within {} ms)", corner_ids_[i],
                     std::chrono::duration_cast<std::chrono::milliseconds>(
                         dds::Topic<CornerState>::qos(node::topic_timing(vehicle_, options_.clock)).deadline.value())
                         .count());
      }
      if (fresh & kLostByParticipant) {
        spdlog::warn("supervisor: corner {}: its participant left or its lease ran out", corner_ids_[i]);
      }
      lost_reasons_logged_[i] |= why;
      any_lost = true;
    }
    // Said at once: a vehicle that stopped sends no sample to tick on.
    if (any_lost && core_.apply_losses()) publish_health(last_tick_ns_);
  }
  feed_reports();
  // Skip ahead over a row nobody will complete (a restart of the vehicle).
  const Row& next = rows_[next_sequence_ % kRing];
  if (next.sequence != next_sequence_) {
    for (std::uint64_t s = next_sequence_ + 1; s < next_sequence_ + kRing; ++s) {
      if (rows_[s % kRing].sequence == s &&
          std::chrono::steady_clock::now() - rows_[s % kRing].first_seen > std::chrono::nanoseconds(4 * period_ns_)) {
        next_sequence_ = s;
        break;
      }
    }
  }
  while (row_ready(rows_[next_sequence_ % kRing])) {
    if (!lockstep_start_ready()) return;  // the row waits; the loop's next pump (1 ms) looks again
    process(rows_[next_sequence_ % kRing]);
    feed_reports();
  }
}

bool SupervisorNode::lockstep_start_ready() {
  if (options_.clock != node::Clock::kLockstep) return true;
  if (!lockstep_start_) {
    // Each corner's demand waits at that corner and at the vehicle.
    std::vector<node::ReadersToMatch> writers;
    for (std::size_t i = 0; i < corner_ids_.size(); ++i) {
      writers.push_back({"SupervisorCommand " + corner_ids_[i] + " (corner, vehicle)",
                         [this, i] { return commands_[i]->matched_readers(); }, 2});
    }
    lockstep_start_.emplace(std::move(writers), options_.lockstep_start_timeout, "supervisor");
  }
  return lockstep_start_->ready(std::chrono::steady_clock::now());
}

void SupervisorNode::drain_inputs(const std::atomic<bool>* source) {
  // Only the reader whose thread this is (corner_node.cpp says why).
  if (source == &motion_ready_) drain_motion();
  if (source == &dampers_ready_) drain_dampers();
  if (source == &samples_ready_) drain_samples();
  if (source == &states_ready_) drain_states();
  if (source == &faults_ready_) drain_faults();
}

void SupervisorNode::drain_motion(Lock lock) {
  node::drain<VehicleMotion>(motion_, lock, mutex_, closing_, [&](const VehicleMotion& m, const dds::SampleMeta&) {
    VehicleMotionIn in;
    std::string why;
    if (!messages::from_wire(m, in, why)) {
      if (node::worth_logging(++counters_.rejected_motion)) spdlog::warn("supervisor: VehicleMotion refused: {}", why);
      return;
    }
    if (!why.empty() && node::worth_logging(++counters_.motion_fields_dropped)) {
      spdlog::warn("supervisor: VehicleMotion: {}; dropped, the accelerations taken", why);
    }
    motions_.insert(motions_.begin(), in);
    if (motions_.size() > 4) motions_.pop_back();
  });
}

void SupervisorNode::drain_dampers(Lock lock) {
  node::drain<DamperCommand>(
      dampers_, lock, mutex_, closing_, [&](const DamperCommand& c, const dds::SampleMeta& meta) {
        const int i = corner_of(c.corner_id().to_string());
        if (i >= 0) {
          const bus::WriterId writer = dds::writer_id(meta.writer);
          if (damper_writers_[static_cast<std::size_t>(i)].admit(writer, node::monotonic_ns()) ==
              bus::Follow::kRefused) {
            if (node::worth_logging(++counters_.foreign_damper_commands)) {
              spdlog::warn("supervisor: DamperCommand of {} from a second writer {} refused ({} so far)",
                           corner_ids_[static_cast<std::size_t>(i)], dds::writer_name(writer),
                           counters_.foreign_damper_commands);
            }
            return;
          }
        }
        // The same content checks as the vehicle's (messages), and a sample
        // to answer: the force balance models the valve from it.
        corner::ActuatorCommand command;
        std::string why;  // from_wire says why it refuses; empty: taken
        if (i < 0) {
          why = "unknown corner";
        } else if (messages::from_wire(c, command, why) && command.answers_sequence == 0) {
          why = "answers no sample";
        }
        if (!why.empty()) {
          if (node::worth_logging(++counters_.rejected_damper_commands)) {
            spdlog::warn("supervisor: DamperCommand of '{}' for sample {} refused: {}", c.corner_id().to_string(),
                         c.answers_sequence(), why);
          }
          return;
        }
        damping_[static_cast<std::size_t>(i)][command.answers_sequence % kDampingRing] = {command.answers_sequence,
                                                                                          command.damping_demand_nspm};
      });
}

void SupervisorNode::drain_samples(Lock lock) {
  node::drain<SensorSample>(samples_, lock, mutex_, closing_, [&](const SensorSample& s, const dds::SampleMeta& meta) {
    const int i = corner_of(s.corner_id().to_string());
    if (i < 0) {
      if (node::worth_logging(++counters_.unknown_corner)) {
        spdlog::warn("supervisor: SensorSample for unknown corner '{}' refused", s.corner_id().to_string());
      }
      return;
    }
    // Each corner's samples from the vehicle's writer followed for it,
    // moving only as the rate allows: one sample numbered 2^62 made the
    // supervisor start over there and report nothing again before.
    const bus::WriterId writer = dds::writer_id(meta.writer);
    const bus::Admit admit = sample_streams_[static_cast<std::size_t>(i)].admit(
        writer, node::monotonic_ns(), s.sequence_number(), s.sample_time_ns());
    if (admit == bus::Admit::kForeignWriter || admit == bus::Admit::kImplausible) {
      auto& count = admit == bus::Admit::kForeignWriter ? counters_.foreign_samples : counters_.implausible_samples;
      if (node::worth_logging(++count)) {
        spdlog::warn("supervisor: SensorSample {} of {} refused: {} (writer {}; {} so far)", s.sequence_number(),
                     corner_ids_[static_cast<std::size_t>(i)], bus::admit_name(admit), dds::writer_name(writer), count);
      }
      return;
    }
    const std::uint64_t seq = s.sequence_number();
    if (seq < next_sequence_) {
      ++counters_.stale_samples;  // processed already (late, repeated or old)
      return;
    }
    if (seq >= next_sequence_ + kRing) {
      // Far ahead: joined a running vehicle, or the vehicle restarted its
      // numbering; start over at this sample.
      spdlog::info("supervisor: joining the sample stream at sequence {}", seq);
      for (auto& r : rows_) r.sequence = 0;
      next_sequence_ = seq;
    }
    Row& row = rows_[seq % kRing];
    if (row.sequence != seq) {
      row.sequence = seq;
      row.time_ns = s.sample_time_ns();
      std::fill(row.accel.begin(), row.accel.end(), std::nan(""));
      std::fill(row.deflection.begin(), row.deflection.end(), std::nan(""));
      std::fill(row.have.begin(), row.have.end(), false);
      row.count = 0;
      row.first_seen = std::chrono::steady_clock::now();
    }
    const auto k = static_cast<std::size_t>(i);
    if (row.have[k]) return;  // repeated
    row.have[k] = true;
    ++row.count;
    const bool valid = (s.validity() & 1) != 0 && (s.validity() & 4) != 0;
    row.accel[k] = valid ? s.body_accel_mps2() : std::nan("");
    row.deflection[k] = valid ? s.deflection_m() : std::nan("");
  });
}

void SupervisorNode::drain_states(Lock lock) {
  node::drain<CornerState>(states_, lock, mutex_, closing_, [&](const CornerState& s, const dds::SampleMeta& meta) {
    ++counters_.states_taken;
    const int i = corner_of(s.corner_id().to_string());
    if (i < 0) return;
    const bus::WriterId writer = dds::writer_id(meta.writer);
    if (state_writers_[static_cast<std::size_t>(i)].admit(writer, node::monotonic_ns()) == bus::Follow::kRefused) {
      if (node::worth_logging(++counters_.foreign_states)) {
        spdlog::warn("supervisor: CornerState of {} from a second writer {} refused ({} so far)",
                     corner_ids_[static_cast<std::size_t>(i)], dds::writer_name(writer), counters_.foreign_states);
      }
      return;
    }
    auto& waiting = waiting_states_[static_cast<std::size_t>(i)];
    waiting.push_back(messages::from_wire(s));
    if (waiting.size() > 8) waiting.erase(waiting.begin());
  });
}

void SupervisorNode::drain_faults(Lock lock) {
  node::drain<CornerFault>(faults_, lock, mutex_, closing_, [&](const CornerFault& f, const dds::SampleMeta& meta) {
    const int i = corner_of(f.corner_id().to_string());
    if (i < 0) return;
    const auto k = static_cast<std::size_t>(i);
    const bus::WriterId writer = dds::writer_id(meta.writer);
    // Only the corner's own service reports its faults: the participant
    // whose CornerState is followed. Another's (a restarted corner's
    // first report, before its state has taken over; or anyone else's) is
    // kept apart and counts only if its participant comes to be followed.
    if (!bus::of_followed_participant(state_writers_[k], writer) && node::worth_logging(++counters_.foreign_faults)) {
      spdlog::info(
          "supervisor: CornerFault of {} from writer {}, not the corner's own service yet: kept apart until its "
          "CornerState is followed ({} so far)",
          corner_ids_[k], dds::writer_name(writer), counters_.foreign_faults);
    }
    fault_reports_[k].keep(writer, f.counter(), messages::from_wire(f), state_writers_[k]);
  });
}

const std::map<std::uint64_t, diagnosis::CornerFaultReport>* SupervisorNode::owner_reports(std::size_t corner) const {
  return fault_reports_[corner].of_owner(state_writers_[corner]);
}

void SupervisorNode::feed_reports() {
  static const std::map<std::uint64_t, diagnosis::CornerFaultReport> kNone;
  for (std::size_t i = 0; i < waiting_states_.size(); ++i) {
    auto& waiting = waiting_states_[i];
    const auto* owned = owner_reports(i);
    const auto& reports = owned != nullptr ? *owned : kNone;
    while (!waiting.empty()) {
      const auto& state = waiting.front();
      auto it = reports.find(state.fault_counter);
      if (it == reports.end() && options_.clock == node::Clock::kRealtime && !reports.empty()) {
        // Real time: the newest report not newer than the state (keep-last
        // 1 may have replaced the exact one), else the oldest we have.
        it = reports.upper_bound(state.fault_counter);
        if (it != reports.begin()) --it;
      }
      if (it == reports.end() && options_.clock == node::Clock::kRealtime && state.fault_counter == 0) {
        // No fault change since the corner started: its report is the
        // empty one it published at start. Under loss that reliable sample
        // may still be on its way; waiting for it made a live corner count
        // as lost (10 % loss: FL lost from 0.21 to 0.47 s).
        static const diagnosis::CornerFaultReport kNoFaults{};
        core_.observe_corner_report(static_cast<int>(i), to_report(state, kNoFaults));
        fed_[i] = {true, state.sequence, state.sample_time_ns, state.fault_counter};
        waiting.erase(waiting.begin());
        continue;
      }
      if (it == reports.end()) break;  // lockstep: wait for it
      core_.observe_corner_report(static_cast<int>(i), to_report(state, it->second));
      fed_[i] = {true, state.sequence, state.sample_time_ns, state.fault_counter};
      waiting.erase(waiting.begin());
    }
  }
}

bool SupervisorNode::reports_ready(std::uint64_t k) const {
  const std::uint64_t due = (k / state_every_) * state_every_;
  if (due < state_every_) return true;
  for (const auto& fed : fed_) {
    if (!fed.have || fed.sequence < due) return false;
  }
  return true;
}

bool SupervisorNode::row_ready(const Row& row) const {
  if (row.sequence != next_sequence_) return false;
  const auto n = static_cast<int>(corner_ids_.size());
  const auto age = std::chrono::steady_clock::now() - row.first_seen;
  if (options_.clock == node::Clock::kLockstep) {
    if (row.count < n && age < options_.lockstep_timeout) return false;
  } else if (row.count < n) {
    const Row& newer = rows_[(row.sequence + 1) % kRing];
    const bool newer_started = newer.sequence == row.sequence + 1;
    const auto half = std::chrono::nanoseconds(period_ns_ / 2);
    if (!(newer_started && age > half) && age < std::chrono::nanoseconds(2 * period_ns_)) return false;
  }
  const std::uint64_t k = row.sequence - 1;
  if (options_.clock == node::Clock::kLockstep && age < options_.lockstep_timeout) {
    const std::int64_t motion_due = static_cast<std::int64_t>((k / motion_every_) * motion_every_) * period_ns_;
    if (motions_.empty() || motions_.front().sample_time_ns < motion_due) return false;
    if (k % supervisor_every_ == 0 && !reports_ready(k)) return false;
    // Each valve's demand for the sample before, as the in-process run has it.
    if (row.sequence > 1) {
      for (const auto& ring : damping_) {
        if (ring[(row.sequence - 1) % kDampingRing].answers != row.sequence - 1) return false;
      }
    }
  }
  return true;
}

void SupervisorNode::process(Row& row) {
  const std::uint64_t k = row.sequence - 1;
  ++counters_.rows;
  const auto n = static_cast<int>(corner_ids_.size());
  if (row.count < n) {
    ++counters_.incomplete_rows;
    if (options_.clock == node::Clock::kLockstep && node::worth_logging(++counters_.lockstep_timeouts)) {
      spdlog::warn("supervisor: lockstep row {} incomplete after {} ms: going on without the missing corners",
                   row.sequence, options_.lockstep_timeout.count());
    }
  }
  if (options_.clock == node::Clock::kLockstep && k % supervisor_every_ == 0 && !reports_ready(k) &&
      node::worth_logging(++counters_.reports_timeouts)) {
    // A state waits for the fault report it names; one that never comes
    // costs every tick the lockstep timeout.
    std::string waiting;
    for (std::size_t i = 0; i < corner_ids_.size(); ++i) {
      const auto* reports = owner_reports(i);
      waiting += " " + corner_ids_[i] + ": " + std::to_string(waiting_states_[i].size()) + " states wait, " +
                 std::to_string(reports != nullptr ? reports->size() : 0) + " reports";
    }
    spdlog::warn("supervisor: lockstep tick at row {} went on without the corners' reports after {} ms ({} so far;{})",
                 row.sequence, options_.lockstep_timeout.count(), counters_.reports_timeouts, waiting);
  }
  // The motion at or before this sample (the newest held otherwise).
  for (const auto& m : motions_) {
    if (m.sample_time_ns <= row.time_ns) {
      if (m.sample_time_ns != core_.motion().sample_time_ns || !core_.motion().valid) core_.observe_motion(m);
      break;
    }
  }
  const double t_s = static_cast<double>(row.time_ns) * 1e-9;
  // The valves act on this sample with what answered the samples before
  // it: each corner's newest demand answering at most row.sequence - 1,
  // if newer than the one passed on before (NaN otherwise: none came, as
  // in-process, and a corner that stopped leaves its valve to fail safe).
  for (std::size_t i = 0; i < damping_.size(); ++i) {
    // (Passed beyond this row: the numbering started again.)
    std::uint64_t newest = damping_passed_[i] < row.sequence ? damping_passed_[i] : 0;
    damping_scratch_[i] = std::nan("");
    for (const auto& d : damping_[i]) {
      if (d.answers < row.sequence && d.answers > newest) {
        newest = d.answers;
        damping_scratch_[i] = d.damping_nspm;
      }
    }
    damping_passed_[i] = newest;
  }
  core_.observe_damping_demands(damping_scratch_.data());
  // A corner whose sample did not come (lost on the way, or given up on
  // after the wait): the core holds its last value for a few samples.
  for (std::size_t i = 0; i < corner_ids_.size(); ++i) lost_scratch_[i] = !row.have[i];
  core_.observe_samples(row.accel.data(), row.deflection.data(), lost_scratch_.get(), t_s);
  if (k % supervisor_every_ == 0) {
    core_.step(t_s);
    publish_tick(row.time_ns);
    log_identification(t_s);
  }
  row.sequence = 0;
  ++next_sequence_;
}

void SupervisorNode::publish_tick(std::int64_t time_ns) {
  ++counters_.ticks;
  const auto& demands = core_.step_demands();
  const auto& health = core_.health();
  for (std::size_t i = 0; i < corner_ids_.size(); ++i) {
    commands_[i]->write(messages::to_wire(corner_ids_[i], ++command_counter_, time_ns, demands[i], health.health));
  }
  body_.write(messages::to_wire(++body_counter_, time_ns, core_.body_motion()));
  const auto now = std::chrono::steady_clock::now();
  last_tick_ns_ = time_ns;
  if (core_.health_changed() || health_counter_ == 0 || now - last_health_publish_ > std::chrono::seconds(1)) {
    publish_health(time_ns);
  }
}

void SupervisorNode::log_test_restart(const VehicleParity::TestRestarts& restarts) {
  if (restarts.count == logged_test_restarts_) return;
  logged_test_restarts_ = restarts.count;
  // Rare on a sound bus; should they flap (a corner's samples coming and
  // going), the first twenty and every hundredth after say so.
  if (restarts.count > 20 && restarts.count % 100 != 0) return;
  std::string what;
  switch (restarts.last_cause) {
    case VehicleParity::RestartCause::kSamplesBack:
      what = fmt::format("samples it could not use, for {:.3f} s", restarts.last_hold_s);
      break;
    case VehicleParity::RestartCause::kOutsideHoldOver:
      what = fmt::format("a corner out or an accelerometer suspected, for {:.3f} s", restarts.last_hold_s);
      break;
    case VehicleParity::RestartCause::kAccelerometersChanged:
      what = "a change of the accelerometers it fits";
      break;
  }
  spdlog::info(
      "supervisor: force balance tests start again at {:.3f} s after {}: testing from {:.3f} s, conclusive from "
      "{:.3f} s ({} so far)",
      restarts.last_at_s, what, restarts.tests_from_s, restarts.conclusive_from_s, restarts.count);
}

void SupervisorNode::log_identification(double t_s) {
  const auto& parity = core_.vehicle_parity();
  if (parity.relearns() != logged_relearns_) {
    // A load placed or taken off: the car it learned is not the car now.
    logged_relearns_ = parity.relearns();
    spdlog::info(
        "supervisor: force balance took a load at {:.3f} s (the {}. since it learned): learning the vehicle again", t_s,
        logged_relearns_);
  }
  log_test_restart(parity.test_restarts());
  if (parity.identifications() == logged_identifications_) return;
  logged_identifications_ = parity.identifications();
  const auto& theta = parity.reference();
  spdlog::info(
      "supervisor: force balance identified the vehicle at {:.3f} s: mass {:.0f} kg, pitch inertia {:.0f}, "
      "roll inertia {:.0f} kg m^2",
      t_s, theta[0], theta[1], theta[2]);
  // A part outside its tolerance from the start is a finding: the tests
  // report it against the configured value in the next seconds.
  const auto fit = [&](const VehicleParity::Refusal& r) {
    const bool damper = r.kind == ParityKind::kDamping;
    return fmt::format(
        "corner {}: {} fitted at {:.3f}{} (standard deviation {:.3f}), outside the configured "
        "+-{:g}{} of {:g}",
        corner_ids_[static_cast<std::size_t>(r.corner)], damper ? "damper scale" : "friction", r.fitted,
        damper ? "" : " N", r.standard_deviation, damper ? 100 * r.tolerance : r.tolerance, damper ? " %" : " N",
        r.nominal);
  };
  for (const auto& r : parity.refusals()) {
    spdlog::warn("supervisor: {}: the configured value stays the reference", fit(r));
  }
  // Outside by less than the fit can tell: the car, at the tolerance's edge.
  for (const auto& r : parity.taken_at_edge()) {
    spdlog::info("supervisor: {}, by less than {:g} standard deviations: taken at the tolerance's edge", fit(r),
                 parity.params().admission_sigmas);
  }
}

void SupervisorNode::publish_health(std::int64_t time_ns) {
  health_.write(messages::to_wire(++health_counter_, time_ns, core_.health(), corner_ids_));
  last_health_publish_ = std::chrono::steady_clock::now();
  if (!core_.health_changed()) return;
  memory_store_.changed(core_.fault_memory());
  const auto& health = core_.health();
  if (health.health != logged_health_) {
    // One line per change of the vehicle's health: degraded is a
    // warning, fail-safe and lost are errors, back to OK is routine.
    const auto level = health.health == diagnosis::Health::kOk         ? spdlog::level::info
                       : health.health == diagnosis::Health::kDegraded ? spdlog::level::warn
                                                                       : spdlog::level::err;
    spdlog::log(level, "supervisor: vehicle {} at {:.3f} s", diagnosis::health_name(health.health),
                static_cast<double>(time_ns) * 1e-9);
    logged_health_ = health.health;
  }
  for (std::size_t i = 0; i < corner_ids_.size(); ++i) {
    if (health.corners[i].alive != logged_alive_[i]) {
      if (!health.corners[i].alive) {
        const unsigned why = lost_reasons_logged_[i];
        // What the reader had then tells a corner that went quiet from one
        // whose writer never matched this reader (an intermittent lockstep
        // stall in CI had every corner lost at 0.21 s: docs/dds.md).
        spdlog::warn("supervisor: corner {} lost ({}; CornerState writers matched {}, states taken {})", corner_ids_[i],
                     why == 0                    ? "no CornerState for the corner timeout of vehicle time"
                     : why == kLostByDeadline    ? "deadline"
                     : why == kLostByParticipant ? "participant"
                                                 : "deadline and participant",
                     states_.matched_writers(), counters_.states_taken);
      } else {
        spdlog::info("supervisor: corner {} alive", corner_ids_[i]);
        lost_reasons_logged_[i] = 0;
      }
      logged_alive_[i] = health.corners[i].alive;
    }
  }
}

void SupervisorNode::on_clear_request(const FaultClearRequest& wire, const dds::SampleMeta& meta) {
  std::lock_guard lock(mutex_);
  if (closing_ || !started_) return;
  const auto reply = node::answer_clear_request(
      wire, meta, "supervisor", [this](std::uint32_t code) { return core_.clear_fault_memory(code); },
      counters_.rejected_clear_requests);
  if (!reply) return;
  ++counters_.clear_requests;
  clear_replies_.write(messages::to_wire(*reply));
  // The memory as it is now goes out with the next tick's VehicleFaultState
  // (the core marks it changed); the file is written at once.
  memory_store_.changed(core_.fault_memory());
}

void SupervisorNode::run(const std::atomic<bool>& stop) {
  spdlog::info("supervisor: running ({} clock, {} corners)",
               options_.clock == node::Clock::kLockstep ? "lockstep" : "real-time", corner_ids_.size());
  service_manager_.ready("supervisor running");
  // Rows are processed by the readers' threads; this one closes rows a
  // silent corner leaves open, and applies losses.
  int loops = 0;
  while (!stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    pump(nullptr);
    // Past the node's lock: fed only while the loop goes round.
    service_manager_.progress();
    if (++loops % 20 == 0) {
      memory_store_.flush();
      if (std::chrono::steady_clock::now() - last_snapshot_ >
          std::chrono::duration<double>(options_.snapshot_period_s)) {
        save_snapshot();
        last_snapshot_ = std::chrono::steady_clock::now();
      }
      // In real time the health goes out at 1 Hz even with no tick (a
      // stopped vehicle), so a listener can tell a quiet vehicle from a
      // supervisor that is gone. Lockstep's stream stays the ticks'.
      std::lock_guard lock(mutex_);
      if (options_.clock == node::Clock::kRealtime && health_counter_ > 0 &&
          std::chrono::steady_clock::now() - last_health_publish_ > std::chrono::seconds(1)) {
        publish_health(last_tick_ns_);
      }
    }
  }
  service_manager_.stopping();
  {
    // The end of the operation cycle (a kill leaves it to the next start).
    std::lock_guard lock(mutex_);
    core_.end_operation_cycle();
    memory_store_.changed(core_.fault_memory());
  }
  memory_store_.flush();
  save_snapshot();
  std::lock_guard lock(mutex_);
  spdlog::info(
      "supervisor: stopped after {} rows ({} incomplete, {} lost corner values held), {} ticks, {} "
      "unknown-corner samples",
      counters_.rows, counters_.incomplete_rows, core_.held_samples(), counters_.ticks, counters_.unknown_corner);
}

}  // namespace suspension::supervisor
