#pragma once
// The supervisor over DDS: takes every corner's SensorSample (the modal
// estimate and the vehicle estimator need each sample), CornerState with
// the CornerFault it refers to, and VehicleMotion; runs the supervisor core
// on its own thread; publishes SupervisorCommand per corner and BodyMotion
// every tick, VehicleFaultState on change and at 1 Hz.
//
// Samples are assembled into rows (one sample of every corner, by sequence
// number) and processed in order. Lockstep: a row is processed when it is
// complete and the VehicleMotion and corner reports due before it have
// arrived (supervisor_core.h "Timing"). Real time: a row is processed when
// complete, or once a newer row has started and the row is more than half
// a sample period old (a corner that stays silent is then missing, NaN).
//
// A corner is lost on the core's vehicle-time timeout (no CornerState for
// corner_timeout_s), on its CornerState deadline (per instance), or when its
// participant leaves or its lease expires (named "suspension-corner-ID"):
// writer liveliness is not used, Fast DDS 2.9 does not report one lost
// writer among several (docs/dds.md, "Reliable repair").

#include "bus/reports_by_writer.h"
#include "dds/participant.h"
#include "dds/topics.h"
#include "interfaces/corner_io.h"
#include "node_support/drain.h"
#include "node_support/fault_memory_store.h"
#include "node_support/lockstep_start.h"
#include "node_support/node_options.h"
#include "node_support/service_manager.h"
#include "supervisor/core/supervisor_core.h"

#include "suspension/vehicle_config.pb.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace suspension::supervisor {

struct SupervisorNodeOptions {
  node::Clock clock = node::Clock::kRealtime;
  std::chrono::milliseconds lockstep_timeout{2000};
  // Lockstep: how long the first tick waits for its writers' readers.
  std::chrono::milliseconds lockstep_start_timeout{10000};
  // The fault memory's file (empty: kept only while running).
  std::string fault_memory_path;
  // What the vehicle-level diagnosis learned (core's snapshot()), restored
  // at start and saved every snapshot_period_s (wall clock) and at the
  // stop; empty: learned again at every start.
  std::string snapshot_path;
  double snapshot_period_s = 10;
};

struct SupervisorNodeCounters {
  std::uint64_t rows = 0, incomplete_rows = 0, ticks = 0, unknown_corner = 0, rejected_motion = 0,
                motion_fields_dropped = 0, rejected_damper_commands = 0;
  std::uint64_t stale_samples = 0, lockstep_timeouts = 0, reports_timeouts = 0, corners_lost = 0;
  // Refused by the bus rules (common/bus): from a writer that is not the
  // one followed for that corner, or a sample the stream cannot have.
  std::uint64_t foreign_samples = 0, implausible_samples = 0, foreign_damper_commands = 0, foreign_states = 0,
                foreign_faults = 0;
  std::uint64_t clear_requests = 0, rejected_clear_requests = 0;
  std::uint64_t states_taken = 0;  // CornerStates taken from the reader, every corner
};

class SupervisorNode {
 public:
  SupervisorNode(const config::VehicleConfig& vehicle, dds::Participant& participant, SupervisorNodeOptions options);
  ~SupervisorNode();

  void run(const std::atomic<bool>& stop);
  // The participant listener's evidence (Participant options hook).
  void on_participant(const std::string& name, bool alive);

  const SupervisorNodeCounters& counters() const { return counters_; }

 private:
  struct Row {
    std::uint64_t sequence = 0;
    std::int64_t time_ns = 0;
    std::vector<double> accel, deflection;
    std::vector<bool> have;
    int count = 0;
    std::chrono::steady_clock::time_point first_seen;
  };
  struct HeldState {
    bool have = false;
    std::uint64_t sequence = 0;
    std::int64_t time_ns = 0;
    std::uint64_t fault_counter = 0;
  };

  int corner_of(const std::string& id) const;
  void wake(std::atomic<bool>& ready);
  void pump(const std::atomic<bool>* source);
  void drain_inputs(const std::atomic<bool>* source);
  // One per reader, each on its reader's thread.
  // kTakeThenLock from any thread but the reader's own (node_support/drain.h).
  using Lock = node::DrainLock;
  void drain_motion(Lock lock = Lock::kHeld);
  void drain_dampers(Lock lock = Lock::kHeld);
  void drain_samples(Lock lock = Lock::kHeld);
  void drain_states(Lock lock = Lock::kHeld);
  void drain_faults(Lock lock = Lock::kHeld);
  // Lockstep: whether the first tick may go (its writers' readers are
  // matched); always true in real time.
  bool lockstep_start_ready();
  bool row_ready(const Row& row) const;
  bool reports_ready(std::uint64_t k) const;
  void feed_reports();
  void process(Row& row);
  void publish_tick(std::int64_t time_ns);
  void publish_health(std::int64_t time_ns);
  // A line when the force balance has identified the vehicle, and one per
  // part it found outside its tolerance.
  void log_identification(double t_s);
  void log_test_restart(const VehicleParity::TestRestarts& restarts);
  void on_clear_request(const FaultClearRequest& request, const dds::SampleMeta& meta);
  void restore_snapshot();
  void save_snapshot();

  config::VehicleConfig vehicle_;
  SupervisorNodeOptions options_;
  SupervisorCore core_;
  node::FaultMemoryStore memory_store_;
  node::ServiceManager service_manager_;  // systemd's readiness and watchdog
  std::vector<std::string> corner_ids_;
  std::int64_t period_ns_;
  std::uint64_t supervisor_every_, motion_every_, state_every_;

  std::chrono::steady_clock::time_point last_snapshot_{};

  std::mutex mutex_;  // everything below; taken by whichever thread delivers
  bool closing_ = false;
  bool started_ = false;                               // set at the end of the constructor: readers deliver before that
  std::optional<node::LockstepStart> lockstep_start_;  // lockstep: the first tick held for every reader
  std::atomic<bool> samples_ready_{true}, motion_ready_{true}, states_ready_{true}, faults_ready_{true},
      dampers_ready_{true};
  // Why a corner was taken for lost since the last look, set from the
  // middleware's threads (kLostBy* bits). Declared before the readers and
  // touched by their deadline callbacks without the lock, so it outlives
  // them (destroyed after them, it was written freed: ASan, a deadline
  // missed while the node shut down).
  static constexpr unsigned kLostByDeadline = 1, kLostByParticipant = 2;
  std::vector<std::atomic<unsigned>> lost_flags_;
  dds::TopicReader<SensorSample> samples_;
  dds::TopicReader<VehicleMotion> motion_;
  dds::TopicReader<CornerState> states_;
  dds::TopicReader<CornerFault> faults_;
  // What each corner asked of its valve (the force balance models the
  // valves as the actuators follow them), by the sample it answers.
  dds::TopicReader<DamperCommand> dampers_;
  std::vector<std::unique_ptr<dds::TopicWriter<SupervisorCommand>>> commands_;  // per corner
  dds::TopicWriter<BodyMotion> body_;
  dds::TopicWriter<VehicleFaultState> health_;
  dds::TopicWriter<FaultClearReply> clear_replies_;
  dds::TopicReader<FaultClearRequest> clear_requests_;  // after the writer it answers with
  std::int64_t last_tick_ns_ = 0;

  std::vector<Row> rows_;                             // a ring, by sequence number
  std::uint64_t next_sequence_ = 1;                   // the row to process next
  std::vector<supervisor::VehicleMotionIn> motions_;  // newest first, a few
  // Per corner: states waiting for their fault report, the fault reports
  // by counter (a few), and the newest state fed to the core.
  std::vector<std::vector<corner::CornerStateOut>> waiting_states_;
  // Fault reports are kept per writer (bus/reports_by_writer.h): a
  // CornerFault counts only from the participant whose CornerState is
  // followed (the corner's own service); one from another is kept apart
  // until it is, and a forged high counter cannot push the real reports out.
  std::vector<bus::ReportsByWriter<diagnosis::CornerFaultReport>> fault_reports_;
  std::vector<bus::FollowedStream> sample_streams_;  // per corner: the vehicle's writer
  std::vector<bus::WriterFollower> state_writers_;   // per corner: the corner's CornerState writer
  std::vector<bus::WriterFollower> damper_writers_;  // per corner: the corner's DamperCommand writer
  const std::map<std::uint64_t, diagnosis::CornerFaultReport>* owner_reports(std::size_t corner) const;
  std::vector<HeldState> fed_;
  struct DampingDemand {
    std::uint64_t answers = 0;
    double damping_nspm = 0;
  };
  static constexpr std::size_t kDampingRing = 16;
  std::vector<std::array<DampingDemand, kDampingRing>> damping_;  // per corner, by answers % ring
  std::vector<double> damping_scratch_;
  std::vector<std::uint64_t> damping_passed_;  // per corner: the newest answer given to the core
  std::unique_ptr<bool[]> lost_scratch_;       // per corner: its sample of the row did not come
  // Every reason a corner was taken for lost in its current absence
  // (logged once each, cleared when it is heard again).
  std::vector<unsigned> lost_reasons_logged_;
  std::uint64_t command_counter_ = 0, body_counter_ = 0, health_counter_ = 0;
  std::chrono::steady_clock::time_point last_health_publish_{};
  std::uint32_t logged_identifications_ = 0, logged_relearns_ = 0, logged_test_restarts_ = 0;
  SupervisorNodeCounters counters_;
  Health logged_health_ = Health::kOk;
  std::vector<bool> logged_alive_;
};

}  // namespace suspension::supervisor
