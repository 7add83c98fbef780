#include "corner/node/corner_node.h"

#include "config/vehicle_config.h"
#include "corner/snapshot/corner_snapshot_file.h"
#include "messages/messages.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <thread>
#include <utility>

namespace suspension::corner {

CornerNode::CornerNode(const config::VehicleConfig& vehicle, int corner_index, dds::Participant& participant,
                       CornerNodeOptions options)
    : vehicle_(vehicle),
      corner_id_(vehicle.corner(corner_index).id()),
      options_(std::move(options)),
      core_(vehicle, corner_index),
      memory_store_(options_.fault_memory_path, "corner-" + corner_id_),
      period_ns_(std::llround(1e9 / vehicle.sample_rate_hz())),
      supervisor_period_ns_(std::llround(1e9 / vehicle.dds().supervisor_rate_hz())),
      supervisor_every_(config::samples_per_period(vehicle.sample_rate_hz(), vehicle.dds().supervisor_rate_hz())),
      motion_every_(config::samples_per_period(vehicle.sample_rate_hz(), vehicle.dds().vehicle_motion_rate_hz())),
      samples_(participant, dds::Topic<SensorSample>::name,
               dds::Topic<SensorSample>::qos(node::topic_timing(vehicle, options_.clock)).with_depth(16),
               dds::ReaderEvents<SensorSample>::waking([this] { wake(samples_ready_); }), corner_id_),
      supervisor_(participant, dds::Topic<SupervisorCommand>::name,
                  dds::Topic<SupervisorCommand>::qos(node::topic_timing(vehicle, options_.clock)),
                  dds::ReaderEvents<SupervisorCommand>::waking([this] { wake(supervisor_ready_); },
                                                               [this](const SupervisorCommand& key, std::uint32_t) {
                                                                 if (key.corner_id() == corner_id_)
                                                                   supervisor_deadline_missed_.store(true);
                                                               }),
                  corner_id_),
      motion_(participant, dds::Topic<VehicleMotion>::name,
              dds::Topic<VehicleMotion>::qos(node::topic_timing(vehicle, options_.clock)),
              dds::ReaderEvents<VehicleMotion>::waking([this] { wake(motion_ready_); })),
      commands_(participant, dds::Topic<DamperCommand>::name,
                dds::Topic<DamperCommand>::qos(node::topic_timing(vehicle, options_.clock)), dds::WriterEvents{},
                corner_id_),
      states_(participant, dds::Topic<CornerState>::name,
              dds::Topic<CornerState>::qos(node::topic_timing(vehicle, options_.clock)), dds::WriterEvents{},
              corner_id_),
      faults_(participant, dds::Topic<CornerFault>::name,
              dds::Topic<CornerFault>::qos(node::topic_timing(vehicle, options_.clock)), dds::WriterEvents{},
              corner_id_),
      clear_replies_(participant, dds::Topic<FaultClearReply>::name,
                     dds::Topic<FaultClearReply>::qos(node::topic_timing(vehicle, options_.clock))),
      clear_requests_(
          participant, dds::Topic<FaultClearRequest>::name,
          dds::Topic<FaultClearRequest>::qos(node::topic_timing(vehicle, options_.clock)),
          dds::ReaderEvents<FaultClearRequest>::delivering(
              [this](const FaultClearRequest& r, const dds::SampleMeta& meta) { on_clear_request(r, meta); })),
      sample_stream_(node::followed_stream(vehicle, period_ns_)),
      supervisor_stream_(node::followed_stream(vehicle, supervisor_period_ns_)) {
  restore_snapshot();
  memory_store_.restore(core_.fault_memory_to_restore());
  last_snapshot_ = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(mutex_);
    // The state a late subscriber finds before the first sample: the fault
    // memory as restored.
    publish_faults(0);
    started_ = true;
  }
  // What came before the start waited in its readers and would wait for
  // that reader's next sample; in lockstep the vehicle's first sample has
  // none until it is answered. Taken once here, with mutex_ free while each
  // reader is taken, as the supervisor does (supervisor_node.cpp says why:
  // holding it here deadlocked against a delivering thread).
  drain_motion(Lock::kTakeThenLock);
  drain_supervisor(Lock::kTakeThenLock);
  drain_samples(Lock::kTakeThenLock);
}

CornerNode::~CornerNode() {
  // Readers may still deliver while the members go: from now on they
  // return at once (pump() checks under the lock).
  std::lock_guard lock(mutex_);
  closing_ = true;
}

void CornerNode::restore_snapshot() {
  if (options_.snapshot_path.empty()) return;
  CornerSnapshot snapshot;
  std::string why;
  if (!corner::load_snapshot(options_.snapshot_path, snapshot, why)) {
    spdlog::warn("corner {}: no estimator snapshot restored from '{}': {}; starting from the configuration", corner_id_,
                 options_.snapshot_path, why);
    return;
  }
  if (!core_.restore_estimator(snapshot, why)) {
    spdlog::warn("corner {}: estimator snapshot '{}' ignored: {}", corner_id_, options_.snapshot_path, why);
  } else {
    spdlog::info("corner {}: estimator restored from '{}'", corner_id_, options_.snapshot_path);
  }
  // The diagnosis' references on their own: a restarted corner tests at
  // full sensitivity at once; without them it learns again.
  if (!core_.restore_diagnosis(snapshot, why)) {
    spdlog::warn("corner {}: diagnosis references of '{}' not restored: {}; learning them again", corner_id_,
                 options_.snapshot_path, why);
    return;
  }
  spdlog::info("corner {}: diagnosis references restored from '{}': testing at full sensitivity", corner_id_,
               options_.snapshot_path);
}

void CornerNode::save_snapshot() {
  if (options_.snapshot_path.empty()) return;
  CornerSnapshot snapshot;
  {
    std::lock_guard lock(mutex_);
    snapshot = core_.snapshot(last_t_s_);
  }
  std::string why;
  if (!corner::save_snapshot(snapshot, options_.snapshot_path, why)) {
    spdlog::warn("corner {}: estimator snapshot not saved to '{}': {}", corner_id_, options_.snapshot_path, why);
  }
}

void CornerNode::publish_faults(std::int64_t time_ns) {
  faults_.write(messages::to_wire(corner_id_, core_.fault_counter(), time_ns, core_.fault_report()));
  ++counters_.fault_reports;
  memory_store_.changed(core_.fault_memory());
}

void CornerNode::on_clear_request(const FaultClearRequest& wire, const dds::SampleMeta& meta) {
  std::lock_guard lock(mutex_);
  if (closing_ || !started_) return;
  const auto reply = node::answer_clear_request(
      wire, meta, corner_id_, [this](std::uint32_t code) { return core_.clear_fault_memory(code); },
      counters_.rejected_clear_requests);
  if (!reply) return;
  ++counters_.clear_requests;
  if (!clear_replies_.write(messages::to_wire(*reply))) ++counters_.write_failures;
  publish_faults(last_sample_time_ns_ == std::numeric_limits<std::int64_t>::min() ? 0 : last_sample_time_ns_);
}

void CornerNode::wake(std::atomic<bool>& ready) {
  // The sample is processed on the thread that delivered it: a hand-over
  // to another thread costs two context switches per sample, which on a
  // 2-core virtual machine is most of the budget.
  pump(&ready);
}

void CornerNode::pump(const std::atomic<bool>* source) {
  std::lock_guard lock(mutex_);
  if (closing_ || !started_) return;  // data that came early waits in its reader
  drain_inputs(source);
  using clock = std::chrono::steady_clock;
  while (pending_count_ > 0) {
    if (!lockstep_start_ready()) return;  // the sample waits; the next pump (the loop's, 20 ms) looks again
    const SensorReading& next = pending_[pending_head_];
    if (!inputs_ready(next)) {
      if (waiting_since_ == clock::time_point{}) waiting_since_ = clock::now();
      if (clock::now() - waiting_since_ < options_.lockstep_timeout) return;  // the input that is due wakes us
      if (node::worth_logging(++counters_.lockstep_timeouts)) {
        spdlog::warn("corner {}: lockstep inputs for sample {} did not come within {} ms: going on without them",
                     corner_id_, next.sequence_number, options_.lockstep_timeout.count());
      }
    }
    waiting_since_ = {};
    const SensorReading reading = next;
    pending_head_ = (pending_head_ + 1) % pending_.size();
    --pending_count_;
    process(reading);
  }
}

bool CornerNode::lockstep_start_ready() {
  if (options_.clock != node::Clock::kLockstep) return true;
  if (!lockstep_start_) {
    // Its command waits at the vehicle, its state at the supervisor and the vehicle.
    lockstep_start_.emplace(
        std::vector<node::ReadersToMatch>{
            {"DamperCommand (the vehicle)", [this] { return commands_.matched_readers(); }, 1},
            {"CornerState (supervisor, vehicle)", [this] { return states_.matched_readers(); }, 2}},
        options_.lockstep_start_timeout, "corner " + corner_id_);
  }
  return lockstep_start_->ready(std::chrono::steady_clock::now());
}

void CornerNode::drain_inputs(const std::atomic<bool>* source) {
  // Only the reader whose thread this is: taking from another reader here
  // could wait for that reader's lock while its own thread, holding it,
  // waits for ours.
  if (source == &motion_ready_) drain_motion();
  if (source == &supervisor_ready_) drain_supervisor();
  if (source == &samples_ready_) drain_samples();
}

void CornerNode::drain_motion(Lock lock) {
  node::drain<VehicleMotion>(motion_, lock, mutex_, closing_, [&](const VehicleMotion& m, const dds::SampleMeta&) {
    interfaces::VehicleMotionIn in;
    std::string why;
    if (!messages::from_wire(m, in, why)) {
      if (node::worth_logging(++counters_.rejected_motion))
        spdlog::warn("corner {}: VehicleMotion refused: {}", corner_id_, why);
      return;
    }
    // Newest first, by vehicle time.
    std::rotate(motions_.rbegin(), motions_.rbegin() + 1, motions_.rend());
    motions_[0].time_ns = in.sample_time_ns;
    motions_[0].context = {in.speed_mps, in.longitudinal_accel_mps2, in.lateral_accel_mps2};
  });
}

void CornerNode::drain_supervisor(Lock lock) {
  node::drain<SupervisorCommand>(
      supervisor_, lock, mutex_, closing_, [&](const SupervisorCommand& c, const dds::SampleMeta& meta) {
        std::string why;
        SupervisorDemand demand;
        if (c.corner_id() != corner_id_) {
          // In this corner's partition but addressed to another: a writer that
          // has its partitions wrong. Refused, counted, and it does not take
          // over as the supervisor's writer.
          if (node::worth_logging(++counters_.rejected_commands)) {
            spdlog::warn("corner {}: SupervisorCommand refused: addressed to corner '{}'", corner_id_,
                         c.corner_id().to_string());
          }
          return;
        }
        // A command answers a sample the vehicle has sent: one far ahead of the
        // newest sample here (vehicle time 0 before the first) is no
        // supervisor's, and must not move the stream (a command "computed for
        // 2^62 ns" silenced the corner's supervisor input before).
        const std::int64_t max_ahead_ns = 2 * supervisor_period_ns_ + 16 * period_ns_;
        const std::int64_t newest_ns =
            last_sample_time_ns_ == std::numeric_limits<std::int64_t>::min() ? 0 : last_sample_time_ns_;
        const bus::WriterId writer = dds::writer_id(meta.writer);
        std::int64_t ahead_ns = 0;
        if (__builtin_sub_overflow(c.sample_time_ns(), newest_ns, &ahead_ns) || ahead_ns > max_ahead_ns) {
          if (node::worth_logging(++counters_.rejected_commands)) {
            spdlog::warn(
                "corner {}: SupervisorCommand refused: computed for {} ns, ahead of the newest sample at {} ns (writer "
                "{}; {} refused so far)",
                corner_id_, c.sample_time_ns(), newest_ns, dds::writer_name(writer), counters_.rejected_commands);
          }
          return;
        }
        // One supervisor is followed; its ticks move forward at its rate.
        const auto ticks =
            static_cast<std::uint64_t>(std::max<std::int64_t>(0, c.sample_time_ns()) / supervisor_period_ns_);
        const bus::Admit admit = supervisor_stream_.admit(writer, node::monotonic_ns(), ticks, c.sample_time_ns());
        if (admit == bus::Admit::kForeignWriter || admit == bus::Admit::kImplausible) {
          if (node::worth_logging(++counters_.rejected_commands)) {
            spdlog::warn("corner {}: SupervisorCommand refused: {} (writer {}, computed for {} ns; {} refused so far)",
                         corner_id_, bus::admit_name(admit), dds::writer_name(writer), c.sample_time_ns(),
                         counters_.rejected_commands);
          }
          return;
        }
        // Counters are per writer: a restarted (or standby) supervisor starts
        // its own. Vehicle time must still move forward.
        if (admit == bus::Admit::kNewWriter) {
          if (last_supervisor_counter_ != 0) {
            spdlog::info("corner {}: supervisor commands from a new writer {}", corner_id_, dds::writer_name(writer));
          }
          last_supervisor_counter_ = 0;
        }
        if (c.counter() <= last_supervisor_counter_) {
          why = "counter " + std::to_string(c.counter()) + " is not newer than " +
                std::to_string(last_supervisor_counter_);
        } else if (c.sample_time_ns() <= demands_[0].time_ns) {
          why = "computed for " + std::to_string(c.sample_time_ns()) + " ns, not after the one held";
        } else if (!messages::from_wire(c, demand, why)) {
        }
        if (!why.empty()) {
          if (node::worth_logging(++counters_.rejected_commands)) {
            spdlog::warn("corner {}: SupervisorCommand refused: {}", corner_id_, why);
          }
          return;
        }
        last_supervisor_counter_ = c.counter();
        std::rotate(demands_.rbegin(), demands_.rbegin() + 1, demands_.rend());
        demands_[0].time_ns = c.sample_time_ns();
        demands_[0].demand = demand;
      });
}

void CornerNode::drain_samples(Lock lock) {
  node::drain<SensorSample>(samples_, lock, mutex_, closing_, [&](const SensorSample& s, const dds::SampleMeta& meta) {
    if (s.corner_id() != corner_id_) return;  // another corner's (the supervisor counts unknown ones)
    // One vehicle is followed, and its numbering moves only as far as the
    // rate allows: one sample numbered 2^62 silenced the corner before.
    const bus::WriterId writer = dds::writer_id(meta.writer);
    const bus::Admit admit =
        sample_stream_.admit(writer, node::monotonic_ns(), s.sequence_number(), s.sample_time_ns());
    if (admit == bus::Admit::kForeignWriter || admit == bus::Admit::kImplausible) {
      // Counted by the stream (sample_stream_.counters()).
      const auto& counted = sample_stream_.counters();
      const std::uint64_t count = admit == bus::Admit::kForeignWriter ? counted.foreign_writer : counted.implausible;
      if (node::worth_logging(count)) {
        spdlog::warn("corner {}: SensorSample {} refused: {} (writer {}; {} so far)", corner_id_, s.sequence_number(),
                     bus::admit_name(admit), dds::writer_name(writer), count);
      }
      return;
    }
    if (admit == bus::Admit::kNewWriter && sample_stream_.counters().new_writers > 1) {
      spdlog::info("corner {}: samples from a new vehicle writer {}", corner_id_, dds::writer_name(writer));
    }
    if (pending_count_ == pending_.size()) {
      // Nobody waits this long in real time; drop the oldest.
      pending_head_ = (pending_head_ + 1) % pending_.size();
      --pending_count_;
    }
    pending_[(pending_head_ + pending_count_) % pending_.size()] = messages::from_wire(s);
    ++pending_count_;
  });
}

bool CornerNode::inputs_ready(const SensorReading& reading) const {
  if (options_.clock != node::Clock::kLockstep) return true;
  const std::int64_t k = static_cast<std::int64_t>(reading.sequence_number) - 1;
  if (k < 0) return true;
  const auto motion_every = static_cast<std::int64_t>(motion_every_);
  const std::int64_t motion_due_ns = (k / motion_every) * motion_every * period_ns_;
  if (motions_[0].time_ns < motion_due_ns) return false;
  if (k >= 1) {
    const auto sup_every = static_cast<std::int64_t>(supervisor_every_);
    const std::int64_t tick_due_ns = ((k - 1) / sup_every) * sup_every * period_ns_;
    if (demands_[0].time_ns < tick_due_ns) return false;
  }
  return true;
}

SupervisorDemand CornerNode::demand_for(std::int64_t time_ns) const {
  // The newest demand computed before the sample, if it still acts on it.
  for (const auto& held : demands_) {
    if (held.time_ns < 0 || held.time_ns >= time_ns) continue;
    return demand_acts_on(held.time_ns, time_ns, supervisor_period_ns_) ? held.demand : SupervisorDemand{};
  }
  return {};
}

VehicleContext CornerNode::context_for(std::int64_t time_ns) const {
  for (const auto& held : motions_) {
    if (held.time_ns >= 0 && held.time_ns <= time_ns) return held.context;
  }
  return {};
}

void CornerNode::process(const SensorReading& reading) {
  ++counters_.samples;
  // Samples closer than half a period to the last one are a burst no
  // sensor produces: refused (the core refuses repeated and old ones).
  if (counters_.commands > 0 && reading.sample_time_ns > last_sample_time_ns_ &&
      reading.sample_time_ns - last_sample_time_ns_ < period_ns_ / 2) {
    if (node::worth_logging(++counters_.too_early)) {
      spdlog::warn("corner {}: sample {} only {} ns after the last: refused ({} so far)", corner_id_,
                   reading.sequence_number, reading.sample_time_ns - last_sample_time_ns_, counters_.too_early);
    }
    return;
  }
  const SupervisorDemand demand = demand_for(reading.sample_time_ns);
  const ActuatorCommand command = core_.step(reading, demand, context_for(reading.sample_time_ns));
  if (command.answers_sequence != reading.sequence_number) return;  // refused by the core (repeated, old)
  last_sample_time_ns_ = reading.sample_time_ns;
  last_t_s_ = static_cast<double>(reading.sample_time_ns) * 1e-9;
  if (!commands_.write(messages::to_wire(corner_id_, ++command_counter_, command))) ++counters_.write_failures;
  ++counters_.commands;
  if (core_.faults_changed()) publish_faults(reading.sample_time_ns);
  if (core_.state_due(reading.sequence_number)) {
    auto state = core_.state();
    state.rejected_commands = counters_.rejected_commands;
    state.rejected_samples +=
        counters_.too_early + sample_stream_.counters().foreign_writer + sample_stream_.counters().implausible;
    states_.write(messages::to_wire(corner_id_, ++state_counter_, state, core_.fault_report().health));
    ++counters_.states;
  }
  const bool lost = core_.supervisor_lost();
  if (lost != supervisor_was_lost_ && reading.sequence_number > 1) {
    if (lost) {
      spdlog::warn("corner {}: no supervisor demand at {:.3f} s: local control only", corner_id_, last_t_s_);
    } else {
      spdlog::info("corner {}: supervisor demands again at {:.3f} s", corner_id_, last_t_s_);
    }
  }
  supervisor_was_lost_ = lost;
}

void CornerNode::run(const std::atomic<bool>& stop) {
  using clock = std::chrono::steady_clock;
  spdlog::info("corner {}: running ({} clock)", corner_id_,
               options_.clock == node::Clock::kLockstep ? "lockstep" : "real-time");
  service_manager_.ready("corner " + corner_id_ + " running");
  // The samples are processed by the readers' threads (wake()); this one
  // only looks after time: lockstep timeouts, deadlines, snapshots.
  while (!stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    pump(nullptr);  // timeouts only: this thread takes from no reader
    // Past the node's lock: fed only while the loop goes round.
    service_manager_.progress();
    if (supervisor_deadline_missed_.exchange(false)) {
      spdlog::debug("corner {}: SupervisorCommand deadline missed", corner_id_);
    }
    if (clock::now() - last_snapshot_ > std::chrono::duration<double>(options_.snapshot_period_s)) {
      save_snapshot();
      last_snapshot_ = clock::now();
    }
    memory_store_.flush();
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
      "corner {}: stopped after {} samples ({} commands, {} too early, {} from a second writer, {} implausible, {} "
      "commands refused)",
      corner_id_, counters_.samples, counters_.commands, counters_.too_early, sample_stream_.counters().foreign_writer,
      sample_stream_.counters().implausible, counters_.rejected_commands);
}

}  // namespace suspension::corner
