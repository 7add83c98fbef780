#pragma once
// The corner service over DDS: takes this corner's SensorSample, the
// supervisor's SupervisorCommand and VehicleMotion, runs the corner core
// (services/corner/core) on its own thread, and publishes DamperCommand at
// once, CornerState at its rate and CornerFault on change. It only
// converts and checks what arrives (rule 3); the core decides.
//
// Which supervisor demand and which VehicleMotion a sample is processed
// with is fixed by vehicle time, not by arrival: the newest demand from a
// tick before the sample, the newest motion at or before it (the order of
// the in-process run, supervisor_core.h "Timing"). With --clock lockstep
// the node waits until those have arrived, so a lockstep run is
// deterministic; in real time it takes what it has, and a demand older
// than five supervisor periods counts as none (local control).

#include "corner/core/corner_core.h"
#include "dds/participant.h"
#include "dds/topics.h"
#include "node_support/drain.h"
#include "node_support/fault_memory_store.h"
#include "node_support/lockstep_start.h"
#include "node_support/node_options.h"
#include "node_support/service_manager.h"

#include "suspension/vehicle_config.pb.h"

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace suspension::corner {

struct CornerNodeOptions {
  node::Clock clock = node::Clock::kRealtime;
  std::string snapshot_path;      // empty: no persistence
  double snapshot_period_s = 10;  // wall clock
  // The fault memory's file (empty: kept only while running), written when
  // a record changes and at the stop.
  std::string fault_memory_path;
  // Lockstep: how long to wait for an input before going on without it.
  std::chrono::milliseconds lockstep_timeout{2000};
  // Lockstep: how long the first answer waits for its writers' readers.
  std::chrono::milliseconds lockstep_start_timeout{10000};
};

struct CornerNodeCounters {
  std::uint64_t samples = 0, commands = 0, states = 0, fault_reports = 0;
  std::uint64_t too_early = 0, rejected_commands = 0, rejected_motion = 0;
  std::uint64_t lockstep_timeouts = 0, write_failures = 0;
  std::uint64_t clear_requests = 0, rejected_clear_requests = 0;
};

class CornerNode {
 public:
  CornerNode(const config::VehicleConfig& vehicle, int corner_index, dds::Participant& participant,
             CornerNodeOptions options);
  ~CornerNode();

  // Runs until `stop` is set; saves the snapshot on the way out.
  void run(const std::atomic<bool>& stop);

  const CornerNodeCounters& counters() const { return counters_; }

 private:
  struct Timed {
    std::int64_t time_ns = -1;
  };
  struct HeldDemand : Timed {
    SupervisorDemand demand;
  };
  struct HeldMotion : Timed {
    VehicleContext context;
  };

  void wake(std::atomic<bool>& ready);
  // Takes what `source`'s reader has (none: nothing) and processes every
  // sample whose inputs are there.
  void pump(const std::atomic<bool>* source);
  void drain_inputs(const std::atomic<bool>* source);
  // kTakeThenLock from any thread but the reader's own (node_support/drain.h).
  using Lock = node::DrainLock;
  void drain_motion(Lock lock = Lock::kHeld);
  void drain_supervisor(Lock lock = Lock::kHeld);
  void drain_samples(Lock lock = Lock::kHeld);
  // Lockstep: whether the first answer may go (its writers' readers are
  // matched); always true in real time.
  bool lockstep_start_ready();
  bool inputs_ready(const SensorReading& reading) const;
  void process(const SensorReading& reading);
  SupervisorDemand demand_for(std::int64_t time_ns) const;
  VehicleContext context_for(std::int64_t time_ns) const;
  void restore_snapshot();
  // Takes the node's lock only to copy what was learned; the file is
  // written (fsync) outside it, off the sample path.
  void save_snapshot();
  void publish_faults(std::int64_t time_ns);
  void on_clear_request(const FaultClearRequest& request, const dds::SampleMeta& meta);

  config::VehicleConfig vehicle_;
  std::string corner_id_;
  CornerNodeOptions options_;
  CornerCore core_;
  node::FaultMemoryStore memory_store_;
  node::ServiceManager service_manager_;  // systemd's readiness and watchdog
  std::int64_t period_ns_;
  std::int64_t supervisor_period_ns_;
  std::uint64_t supervisor_every_, motion_every_;

  std::mutex mutex_;  // the core and everything below; taken by whichever thread delivers
  bool closing_ = false;
  bool started_ = false;
  std::optional<node::LockstepStart> lockstep_start_;  // lockstep: the first answer held for every reader
  std::atomic<bool> samples_ready_{true}, supervisor_ready_{true}, motion_ready_{true};
  // Set by the SupervisorCommand reader's deadline callback, without the
  // lock: declared before the readers so it outlives them.
  std::atomic<bool> supervisor_deadline_missed_{false};
  dds::TopicReader<SensorSample> samples_;
  dds::TopicReader<SupervisorCommand> supervisor_;
  dds::TopicReader<VehicleMotion> motion_;
  dds::TopicWriter<DamperCommand> commands_;
  dds::TopicWriter<CornerState> states_;
  dds::TopicWriter<CornerFault> faults_;
  dds::TopicWriter<FaultClearReply> clear_replies_;
  // Answered on its own thread; after the writer it answers with.
  dds::TopicReader<FaultClearRequest> clear_requests_;

  // Inputs held by vehicle time (the newest few).
  std::array<HeldDemand, 4> demands_{};
  std::array<HeldMotion, 4> motions_{};
  std::uint64_t last_supervisor_counter_ = 0;
  // The vehicle's sample writer and the supervisor's command writer this
  // corner follows, and how far each stream may move (common/bus).
  bus::FollowedStream sample_stream_;
  bus::FollowedStream supervisor_stream_;
  // Samples waiting (lockstep) in arrival order.
  std::array<SensorReading, 64> pending_{};
  std::size_t pending_head_ = 0, pending_count_ = 0;
  std::int64_t last_sample_time_ns_ = std::numeric_limits<std::int64_t>::min();
  std::chrono::steady_clock::time_point waiting_since_{};
  bool supervisor_was_lost_ = true;

  std::uint64_t command_counter_ = 0, state_counter_ = 0;
  double last_t_s_ = 0;
  std::chrono::steady_clock::time_point last_snapshot_;
  CornerNodeCounters counters_;
};

}  // namespace suspension::corner
