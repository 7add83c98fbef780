#include "sim/dds_link.h"

#include "config/vehicle_config.h"
#include "messages/messages.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>

namespace suspension::sim {
namespace {

using clock = std::chrono::steady_clock;

// A steady-clock instant on the system clock (the middleware's reception
// timestamps), through the offset between the two clocks now.
std::int64_t system_ns(clock::time_point t) {
  const auto steady_now = clock::now();
  const auto system_now = std::chrono::system_clock::now();
  const auto at = system_now + std::chrono::duration_cast<std::chrono::system_clock::duration>(t - steady_now);
  return std::chrono::duration_cast<std::chrono::nanoseconds>(at.time_since_epoch()).count();
}

}  // namespace

DdsLink::DdsLink(const config::VehicleConfig& vehicle, DdsLinkOptions options)
    : vehicle_(vehicle),
      options_(std::move(options)),
      supervisor_every_(config::samples_per_period(vehicle.sample_rate_hz(), vehicle.dds().supervisor_rate_hz())),
      period_(std::llround(1e9 / vehicle.sample_rate_hz())) {
  for (const auto& c : vehicle.corner()) corner_ids_.push_back(c.id());
  const auto n = corner_ids_.size();
  states_.assign(n, std::nullopt);
  last_fault_counter_.assign(n, 0);
  last_command_counter_.assign(n, 0);
  command_writers_.assign(n, bus::WriterFollower(node::writer_takeover_ns(vehicle)));
  corner_loops_.assign(n, CornerLoop{});
  fault_writers_.assign(n, bus::WriterId{});
  kept_faults_.resize(n);
  auto participant_options = options_.participant;
  if (participant_options.name.empty()) participant_options.name = "suspension-sim";
  participant_options.on_participant = [this](const std::string& name, bool alive) {
    std::lock_guard lock(seen_mutex_);
    if (alive) {
      seen_names_.insert(name);
    } else {
      if (const auto it = seen_names_.find(name); it != seen_names_.end()) seen_names_.erase(it);
      // Services only: a monitor joins and leaves as it likes.
      if (name.rfind("suspension-corner", 0) == 0 || name.rfind("suspension-supervisor", 0) == 0) {
        spdlog::info("sim: participant '{}' left (or its lease ran out)", name);
      }
    }
  };
  participant_ = std::make_unique<dds::Participant>(participant_options);
  const auto timing = node::topic_timing(vehicle, options_.clock);
  inbox_.reserve(256);
  inbox_taken_.reserve(256);
  // Lockstep waits for every answer, so every arrival wakes the loop; in
  // real time the loop sleeps through its period and what else arrives
  // (states, faults, supervisor commands) waits for its next look.
  const bool wake_on_each = options_.clock == node::Clock::kLockstep;
  auto wake = [this, wake_on_each](std::atomic<bool>& ready) {
    return [this, &ready, wake_on_each] {
      ready.store(true);
      if (wake_on_each) wakeup_.notify();
    };
  };
  // One sample writer per corner, in the corner's partition.
  for (const auto& id : corner_ids_) {
    samples_.push_back(std::make_unique<dds::TopicWriter<SensorSample>>(
        *participant_, dds::Topic<SensorSample>::name, dds::Topic<SensorSample>::qos(timing).with_depth(16),
        dds::WriterEvents{}, id));
  }
  motion_ = std::make_unique<dds::TopicWriter<VehicleMotion>>(*participant_, dds::Topic<VehicleMotion>::name,
                                                              dds::Topic<VehicleMotion>::qos(timing));
  commands_ = std::make_unique<dds::TopicReader<DamperCommand>>(
      *participant_, dds::Topic<DamperCommand>::name, dds::Topic<DamperCommand>::qos(timing).with_depth(16),
      dds::ReaderEvents<DamperCommand>::waking([this] { take_commands(); }).with_refusals(node::refusal_log("sim")),
      "*");
  commands_open_.store(true);
  states_reader_ = std::make_unique<dds::TopicReader<CornerState>>(
      *participant_, dds::Topic<CornerState>::name, dds::Topic<CornerState>::qos(timing),
      dds::ReaderEvents<CornerState>::waking(wake(states_ready_)).with_refusals(node::refusal_log("sim")), "*");
  faults_reader_ = std::make_unique<dds::TopicReader<CornerFault>>(
      *participant_, dds::Topic<CornerFault>::name, dds::Topic<CornerFault>::qos(timing),
      dds::ReaderEvents<CornerFault>::waking(wake(faults_ready_)).with_refusals(node::refusal_log("sim")), "*");
  supervisor_ = std::make_unique<dds::TopicReader<SupervisorCommand>>(
      *participant_, dds::Topic<SupervisorCommand>::name, dds::Topic<SupervisorCommand>::qos(timing).with_depth(8),
      dds::ReaderEvents<SupervisorCommand>::waking(wake(supervisor_ready_)).with_refusals(node::refusal_log("sim")),
      "*");
  health_reader_ = std::make_unique<dds::TopicReader<VehicleFaultState>>(
      *participant_, dds::Topic<VehicleFaultState>::name, dds::Topic<VehicleFaultState>::qos(timing),
      dds::ReaderEvents<VehicleFaultState>::waking(wake(health_ready_)));
}

DdsLink::~DdsLink() = default;

int DdsLink::corner_of(const std::string& id) const {
  for (std::size_t i = 0; i < corner_ids_.size(); ++i) {
    if (corner_ids_[i] == id) return static_cast<int>(i);
  }
  return -1;
}

void DdsLink::wait_for_services() {
  const auto n = static_cast<int>(corner_ids_.size());
  const int supervisors = options_.expect_supervisor ? 1 : 0;
  const auto deadline = clock::now() + options_.discovery_timeout;
  auto samples_matched = [&] {
    int least = 1 << 30;
    for (const auto& w : samples_) least = std::min(least, w->matched_readers());
    return least;
  };
  auto matched = [&] {
    return commands_->matched_writers() >= n && states_reader_->matched_writers() >= n &&
           faults_reader_->matched_writers() >= n && samples_matched() >= 1 + supervisors &&
           motion_->matched_readers() >= n + supervisors && supervisor_->matched_writers() >= supervisors;
  };
  while (!matched()) {
    if (stopping()) throw dds::DdsError("interrupted while waiting for the services");
    if (clock::now() > deadline) {
      std::string missing;
      {
        std::lock_guard lock(seen_mutex_);
        for (const auto& id : corner_ids_) {
          if (!seen_names_.count("suspension-corner-" + id)) missing += " suspension-corner-" + id;
        }
        if (supervisors > 0 && !seen_names_.count("suspension-supervisor")) missing += " suspension-supervisor";
      }
      throw dds::DdsError("services not found on domain " + std::to_string(options_.participant.domain_id) +
                          " within " + std::to_string(options_.discovery_timeout.count()) + " ms:" +
                          (missing.empty() ? std::string(" (participants seen, topics not matched)") : missing));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // A recorder on the bus before the run records it from its first sample:
  // the streams are volatile, and a recorder whose readers matched after
  // the first sample had 15999 of 16000 samples of each corner (a lockstep
  // recording, 1 of 3 runs on a loaded host). Bounded: a recorder told to
  // take other topics has no sample reader to match.
  std::size_t recorders = 0;
  {
    std::lock_guard lock(seen_mutex_);
    recorders = seen_names_.count("suspension-record");
  }
  const auto recorder_deadline = clock::now() + kRecorderMatchWait;
  while (recorders > 0 && samples_matched() < 1 + supervisors + static_cast<int>(recorders) && !stopping() &&
         clock::now() < recorder_deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (recorders > 0 && samples_matched() < 1 + supervisors + static_cast<int>(recorders)) {
    spdlog::info(
        "sim: {} suspension-record participant(s) seen whose SensorSample readers did not all match within "
        "{} ms: they record from when they do",
        recorders, kRecorderMatchWait.count());
  }
  // Matching is seen from this side first; give the other side the same.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  spdlog::info("sim: {} corner services{} found", n, supervisors > 0 ? " and the supervisor" : "");
}

void DdsLink::take_commands() {
  if (!commands_open_.load()) return;  // still being built: the next arrival takes this one too
  // Taken outside the inbox's lock: two delivering threads (shared memory
  // and UDP) may call this at once, each holding the reader's own lock while
  // it does; holding the inbox's lock across take() deadlocked one against
  // the other, and the loop behind them (a lockstep run stalled at start).
  thread_local std::vector<ArrivedCommand> taken;
  taken.clear();
  const auto awaited = awaited_sequence_.load();
  int arrived = 0;
  commands_->take([&](const DamperCommand& c, const dds::SampleMeta& meta) {
    taken.push_back({c, meta, clock::now()});
    if (c.answers_sequence() == awaited) ++arrived;
  });
  if (taken.empty()) return;
  {
    std::lock_guard lock(inbox_mutex_);
    inbox_.insert(inbox_.end(), taken.begin(), taken.end());
  }
  // A repeated command may wake the loop early; it looks and waits again.
  const int total = answers_arrived_.fetch_add(arrived) + arrived;
  if (options_.clock == node::Clock::kLockstep || (arrived > 0 && total >= awaited_answers_.load())) wakeup_.notify();
}

void DdsLink::drain(std::uint64_t sequence, std::int64_t time_ns, std::vector<CommandSlot>& commands,
                    clock::time_point published_at) {
  {
    std::lock_guard lock(inbox_mutex_);
    inbox_taken_.swap(inbox_);
  }
  for (const auto& arrived : inbox_taken_) accept_command(arrived, sequence, time_ns, commands, published_at);
  inbox_taken_.clear();
  if (states_ready_.exchange(false))
    states_reader_->take([&](const CornerState& s, const dds::SampleMeta&) {
      const int i = corner_of(s.corner_id().to_string());
      if (i >= 0) states_[static_cast<std::size_t>(i)] = messages::from_wire(s);
    });
  if (faults_ready_.exchange(false))
    faults_reader_->take([&](const CornerFault& f, const dds::SampleMeta& meta) {
      const int i = corner_of(f.corner_id().to_string());
      if (i < 0) return;
      const auto k = static_cast<std::size_t>(i);
      // A corner's faults come from its own service: the participant whose
      // DamperCommands are followed. Counters are that writer's own (a
      // forged high counter once hid every real report behind it).
      const bus::WriterId writer = dds::writer_id(meta.writer);
      if (!bus::of_followed_participant(command_writers_[k], writer)) {
        // Another participant's: a restarted corner's first report (its
        // restored fault memory) comes before its DamperCommands take over
        // from the old writer's; or anyone else's. Kept apart, it counts
        // once that participant's commands are followed (as the
        // supervisor's, bus/reports_by_writer.h); refused, the restarted
        // corner's was gone for good.
        if (node::worth_logging(++foreign_faults_)) {
          spdlog::info(
              "sim: CornerFault of {} from writer {}, not the corner's own service yet: kept apart until its "
              "DamperCommands are followed ({} so far)",
              corner_ids_[k], dds::writer_name(writer), foreign_faults_);
        }
        kept_faults_[k].keep(writer, f.counter(), messages::from_wire(f), command_writers_[k]);
        return;
      }
      accept_fault(k, writer, f.counter(), messages::from_wire(f));
    });
  // A participant whose reports were kept apart may be followed now.
  for (std::size_t k = 0; k < kept_faults_.size(); ++k) {
    if (kept_faults_[k].writers() == 0) continue;
    auto taken = kept_faults_[k].take_of_owner(command_writers_[k]);
    if (taken.by_counter.empty()) continue;
    spdlog::info("sim: {} CornerFault(s) of {} kept apart taken: its DamperCommands from that service are followed now",
                 taken.by_counter.size(), corner_ids_[k]);
    for (auto& [counter, report] : taken.by_counter) accept_fault(k, taken.writer, counter, std::move(report));
  }
  if (health_ready_.exchange(false)) {
    health_reader_->take([&](const VehicleFaultState& h, const dds::SampleMeta&) {
      // Repeats (a state published again, a restarted supervisor) are
      // told apart by the fault's own times (Simulation::watch_fault_reports).
      latest_vehicle_faults_.clear();
      for (const auto& f : h.faults()) {
        const std::string corner = f.corner_id().to_string();
        latest_vehicle_faults_.push_back({corner.empty() ? -1 : corner_of(corner), messages::from_wire(f)});
        vehicle_faults_.push_back(latest_vehicle_faults_.back());
      }
    });
  }
  if (supervisor_ready_.exchange(false))
    supervisor_->take([&](const SupervisorCommand& c, const dds::SampleMeta&) {
      if (c.sample_time_ns() == supervisor_tick_ns_) ++supervisor_answers_;
    });
}

void DdsLink::accept_fault(std::size_t corner, const bus::WriterId& writer, std::uint64_t counter,
                           diagnosis::CornerFaultReport report) {
  // Counters are the writer's own (a forged high counter once hid every
  // real report behind it): a new writer starts from its own.
  auto& last = last_fault_counter_[corner];
  if (writer != fault_writers_[corner]) {
    fault_writers_[corner] = writer;
    last = 0;
  }
  if (counter < last) return;
  last = counter;
  fault_reports_.emplace_back(static_cast<int>(corner), std::move(report));
}

void DdsLink::accept_command(const ArrivedCommand& arrived, std::uint64_t sequence, std::int64_t time_ns,
                             std::vector<CommandSlot>& commands, clock::time_point published_at) {
  const DamperCommand& c = arrived.message;
  const dds::SampleMeta& meta = arrived.meta;
  const int i = corner_of(c.corner_id().to_string());
  corner::ActuatorCommand command;
  std::string why;
  if (i >= 0) {
    // One writer per corner is followed: a second one (issue 22: a peer
    // answering every sample drove FL's valve) is refused and named; a
    // restarted corner service is followed once the old one has gone
    // quiet, with its own counter.
    const bus::WriterId writer = dds::writer_id(meta.writer);
    const std::int64_t heard_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(arrived.taken_at.time_since_epoch()).count();
    const bus::Follow follow = command_writers_[static_cast<std::size_t>(i)].admit(writer, heard_ns);
    if (follow == bus::Follow::kRefused) {
      if (node::worth_logging(++foreign_commands_)) {
        spdlog::warn("sim: DamperCommand of {} from a second writer {} refused ({} so far)",
                     corner_ids_[static_cast<std::size_t>(i)], dds::writer_name(writer), foreign_commands_);
      }
      return;
    }
    if (follow != bus::Follow::kFollowed) last_command_counter_[static_cast<std::size_t>(i)] = 0;
  }
  if (i < 0) {
    why = "unknown corner '" + c.corner_id().to_string() + "'";
  } else if (c.counter() <= last_command_counter_[static_cast<std::size_t>(i)]) {
    why = "counter " + std::to_string(c.counter()) + " repeated or old";
  } else if (!messages::from_wire(c, command, why)) {
  } else if (c.answers_sequence() > sequence) {
    why = "answers sample " + std::to_string(c.answers_sequence()) + ", never sent";
  }
  if (!why.empty()) {
    if (node::worth_logging(++rejected_)) spdlog::warn("sim: DamperCommand refused: {}", why);
    return;
  }
  const auto k = static_cast<std::size_t>(i);
  last_command_counter_[k] = c.counter();
  // Past the checks above it answers this sample or an earlier one.
  const bool for_an_earlier_sample = c.answers_sequence() < sequence || c.answers_sample_time_ns() != time_ns;
  if (!for_an_earlier_sample && commands[k].received) {
    ++stale_;  // a second answer to this sample
    return;
  }
  // Counted as the loop counts it: answered, in time or late (not stale).
  auto& loop = corner_loops_[k];
  ++loop.answered;
  if (c.answers_sequence() > 0 && sequence - c.answers_sequence() < kWrittenRing) {
    taken_latencies_us_.add(
        std::chrono::duration<double, std::micro>(arrived.taken_at - written_at_[c.answers_sequence() % kWrittenRing])
            .count());
  }
  if (loop.first_answer_ns < 0) {
    // The sample it answers (sequence numbers count the vehicle's samples from 1).
    loop.first_answer_ns = c.answers_sample_time_ns();
    loop.samples_before_first_answer =
        c.answers_sequence() == 0 ? 0 : std::min<std::uint64_t>(c.answers_sequence() - 1, loop.samples);
  }
  if (for_an_earlier_sample) {
    ++late_;  // its sample's period is over: the actuator already moved on
    return;
  }
  // From the middleware's reception time where it has one, else from when
  // the delivering thread took it.
  const std::int64_t published_ns = system_ns(published_at);
  const double latency_us = meta.reception_timestamp_ns > published_ns
                                ? static_cast<double>(meta.reception_timestamp_ns - published_ns) * 1e-3
                                : std::chrono::duration<double, std::micro>(arrived.taken_at - published_at).count();
  latencies_us_.add(latency_us);
  const bool in_time = latency_us * 1e3 <= static_cast<double>(period_.count());
  if (in_time) ++within_period_;
  if (!in_time && options_.clock == node::Clock::kRealtime) {
    ++late_;  // came after the next sample: the actuator held the last command
    return;
  }
  commands[k].received = true;
  commands[k].command = command;
  ++answered_;
}

bool DdsLink::all_answered(const SampleExchange& sample, const std::vector<CommandSlot>& commands,
                           bool need_supervisor) const {
  for (std::size_t i = 0; i < commands.size(); ++i) {
    if ((*sample.published)[i] && !commands[i].received) return false;
  }
  return !need_supervisor || supervisor_answers_ >= static_cast<int>(corner_ids_.size());
}

std::string DdsLink::not_answered(const SampleExchange& sample, const std::vector<CommandSlot>& commands,
                                  bool need_supervisor) const {
  std::string who;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    if ((*sample.published)[i] && !commands[i].received)
      who += (who.empty() ? "corner " : ", corner ") + corner_ids_[i];
  }
  const auto n = static_cast<int>(corner_ids_.size());
  if (need_supervisor && supervisor_answers_ < n) {
    who += (who.empty() ? "" : ", ") + std::string("supervisor (") + std::to_string(supervisor_answers_) + " of " +
           std::to_string(n) + " commands)";
  }
  return who;
}

void DdsLink::exchange(const SampleExchange& sample, std::vector<CommandSlot>& commands) {
  for (auto& c : commands) c.received = false;
  const bool lockstep = options_.clock == node::Clock::kLockstep;
  const bool tick = sample.sample % supervisor_every_ == 0;
  const bool need_supervisor = lockstep && options_.expect_supervisor && tick;
  if (tick) {
    supervisor_tick_ns_ = sample.time_ns;
    supervisor_answers_ = 0;
  }
  if (start_ == clock::time_point{}) start_ = clock::now();
  auto period_start = start_ + period_ * static_cast<std::int64_t>(sample.sample);
  if (!lockstep) {
    // Real time: this period's sample goes out at its start.
    // (A command for the last sample arriving meanwhile is late: the next
    // drain counts it so.)
    std::this_thread::sleep_until(period_start);
    const auto woke = clock::now();
    const auto lateness = woke - period_start;
    if (lateness > period_) ++overruns_;
    if (lateness > period_ / 4) {
      // The host held this process, which is the vehicle, and a vehicle's
      // sensors do not stall. Move the clock on instead of squeezing the
      // next periods: catching up would hand the services samples faster
      // than the sample rate and count their answers late for it.
      start_ += lateness;
      ++clock_slips_;
      clock_slip_ += lateness;
      period_start = woke;
    }
  }
  const auto deadline = period_start + period_;
  if (sample.motion != nullptr) motion_->write(messages::to_wire(++motion_counter_, *sample.motion));
  const auto sequence = sample.sample + 1;
  int expected = 0;
  for (std::size_t i = 0; i < corner_ids_.size(); ++i) expected += (*sample.published)[i] ? 1 : 0;
  awaited_answers_.store(expected);
  answers_arrived_.store(0);
  awaited_sequence_.store(sequence);
  const auto published_at = clock::now();
  written_at_[sequence % kWrittenRing] = published_at;
  for (std::size_t i = 0; i < corner_ids_.size(); ++i) {
    if (!(*sample.published)[i]) continue;
    samples_[i]->write(messages::to_wire(corner_ids_[i], (*sample.readings)[i]));
    ++published_;
    ++corner_loops_[i].samples;
  }
  last_sequence_ = sequence;
  last_time_ns_ = sample.time_ns;
  if (lockstep) {
    const auto give_up = published_at + options_.lockstep_timeout;
    while (true) {
      drain(sequence, sample.time_ns, commands, published_at);
      if (all_answered(sample, commands, need_supervisor) || stopping()) {
        lockstep_timeouts_in_a_row_ = 0;
        break;
      }
      if (clock::now() > give_up) {
        const std::string who = not_answered(sample, commands, need_supervisor);
        ++lockstep_timeouts_;
        // Who stopped first is the cause: the others then wait for the
        // supervisor, which waits for the one that stopped, and stop too.
        if (lockstep_timeouts_in_a_row_ == 0) {
          first_unanswered_sequence_ = sequence;
          first_unanswered_by_ = who;
        }
        if (++lockstep_timeouts_in_a_row_ >= options_.lockstep_unanswered_in_a_row_limit) {
          throw dds::DdsError("lockstep: " + std::to_string(lockstep_timeouts_in_a_row_) +
                              " samples in a row not answered within " +
                              std::to_string(options_.lockstep_timeout.count()) + " ms each (from sample " +
                              std::to_string(first_unanswered_sequence_) + ", first not answered by " +
                              first_unanswered_by_ + "); giving up the run");
        }
        if (node::worth_logging(lockstep_timeouts_)) {
          spdlog::warn("sim: lockstep sample {} not answered within {} ms by {}", sequence,
                       options_.lockstep_timeout.count(), who);
        }
        break;
      }
      wakeup_.wait_for(std::chrono::milliseconds(5));
    }
    return;
  }
  // Real time: whatever answers within the period counts. (Sleeping
  // through the period and draining once near its end was tried: 89 %
  // within the period instead of 96 %, the drain comes too late for the
  // last commands and the latency, by the reception timestamps, was the
  // same: it is the services' share of two cores, not this thread.)
  while (clock::now() < deadline) {
    drain(sequence, sample.time_ns, commands, published_at);
    if (all_answered(sample, commands, false)) break;
    wakeup_.wait_until(deadline);
  }
  drain(sequence, sample.time_ns, commands, published_at);
}

void DdsLink::take_vehicle_faults(std::vector<supervisor::VehicleFault>& out) {
  out.swap(vehicle_faults_);
  vehicle_faults_.clear();
}

void DdsLink::take_fault_reports(std::vector<std::pair<int, diagnosis::CornerFaultReport>>& out) {
  out.swap(fault_reports_);
  fault_reports_.clear();
}

void DdsLink::finish() {
  // The last state and every fault report it refers to.
  const std::uint64_t state_every =
      config::samples_per_period(vehicle_.sample_rate_hz(), vehicle_.dds().corner_state_rate_hz());
  const std::uint64_t due = (last_sequence_ / state_every) * state_every;
  const auto give_up = clock::now() + std::chrono::seconds(2);
  std::vector<CommandSlot> ignored(corner_ids_.size());
  while (clock::now() < give_up) {
    drain(last_sequence_, last_time_ns_, ignored, clock::now());
    bool complete = true;
    for (std::size_t i = 0; i < corner_ids_.size(); ++i) {
      if (!states_[i] || states_[i]->sequence < due || states_[i]->fault_counter > last_fault_counter_[i])
        complete = false;
    }
    if (complete) return;
    wakeup_.wait_for(std::chrono::milliseconds(10));
  }
  spdlog::warn("sim: the corners' last states did not all arrive");
}

report::LoopReport DdsLink::loop_report() const {
  report::LoopReport r;
  r.set_transport("dds");
  r.set_clock(options_.clock == node::Clock::kLockstep ? "lockstep" : "realtime");
  r.set_samples(published_);
  r.set_commands(answered_);
  if (published_ > 0) r.set_within_period_share(static_cast<double>(within_period_) / static_cast<double>(published_));
  r.set_latency_p50_us(latencies_us_.percentile(0.5));
  r.set_latency_p99_us(latencies_us_.percentile(0.99));
  r.set_latency_max_us(latencies_us_.max());
  if (!taken_latencies_us_.empty()) {
    r.set_taken_latency_p50_us(taken_latencies_us_.percentile(0.5));
    r.set_taken_latency_p99_us(taken_latencies_us_.percentile(0.99));
    r.set_taken_latency_max_us(taken_latencies_us_.max());
    r.set_taken_latency_commands(taken_latencies_us_.count());
  }
  r.set_late_commands(late_);
  r.set_stale_commands(stale_);
  r.set_rejected_commands(rejected_);
  r.set_overruns(overruns_);
  r.set_clock_slips(clock_slips_);
  r.set_clock_slip_ms(std::chrono::duration<double, std::milli>(clock_slip_).count());
  r.set_lockstep_waits_timed_out(static_cast<double>(lockstep_timeouts_));
  for (std::size_t i = 0; i < corner_loops_.size(); ++i) {
    const CornerLoop& loop = corner_loops_[i];
    auto* c = r.add_corners();
    c->set_corner_id(corner_ids_[i]);
    c->set_samples(loop.samples);
    c->set_answered(loop.answered);
    c->set_samples_before_first_answer(loop.first_answer_ns < 0 ? loop.samples : loop.samples_before_first_answer);
    if (loop.first_answer_ns >= 0) c->set_first_answer_s(static_cast<double>(loop.first_answer_ns) * 1e-9);
  }
  // A command or fault refused for its writer's partition is from a
  // writer that is not the corner's as much as a second writer is.
  r.set_foreign_commands(foreign_commands_ + (commands_ ? commands_->refused_foreign_partition() : 0));
  r.set_foreign_fault_reports(foreign_faults_ + (faults_reader_ ? faults_reader_->refused_foreign_partition() : 0));
  return r;
}

}  // namespace suspension::sim
