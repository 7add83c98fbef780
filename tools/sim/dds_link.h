#pragma once
// The services over DDS (suspension-sim --dds): the simulator is only the
// vehicle. It publishes every corner's SensorSample and VehicleMotion and
// applies the DamperCommand that answers each sample.
//
//  - lockstep: after publishing a sample the vehicle waits until every
//    corner has answered it and, on supervisor ticks, the supervisor has
//    sent its demands for it (its SupervisorCommand is the barrier): the
//    run is deterministic and reproduces the in-process one.
//  - real time: one sample per period of the wall clock (1 kHz by
//    default); a command that has not arrived by the end of its period is
//    late: counted, the actuator holds the last valid one and goes to its
//    own fail-safe after its timeout. The sensor-to-command latency of every
//    sample is recorded.
//
// Commands are checked: a command for an unknown corner, with non-finite
// values, or answering anything but the sample in flight is refused and
// counted (stale or repeated).

#include "bus/reports_by_writer.h"
#include "dds/participant.h"
#include "dds/topics.h"
#include "dds/wakeup.h"
#include "node_support/node_options.h"
#include "sim/latency_histogram.h"
#include "sim/service_link.h"

#include "suspension/report.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace suspension::sim {

struct DdsLinkOptions {
  node::Clock clock = node::Clock::kLockstep;
  dds::ParticipantOptions participant;
  // How long to wait for the services to appear before giving up.
  std::chrono::milliseconds discovery_timeout{30000};
  // Lockstep: how long one sample may wait for every answer, and after how
  // many such samples in a row the run is given up (a service that stopped
  // answering would otherwise cost lockstep_timeout per sample, for ever).
  std::chrono::milliseconds lockstep_timeout{5000};
  int lockstep_unanswered_in_a_row_limit = 3;
  // Also wait for the supervisor (lockstep barrier, discovery); false runs
  // the corners alone.
  bool expect_supervisor = true;
  // When set (SIGINT/SIGTERM), waiting for the services or for a lockstep
  // answer gives up at once.
  const std::atomic<bool>* stop = nullptr;
};

class DdsLink final : public ServiceLink {
 public:
  DdsLink(const config::VehicleConfig& vehicle, DdsLinkOptions options);
  ~DdsLink() override;

  // Blocks until every corner (and the supervisor) is matched; throws
  // dds::DdsError naming the ones missing.
  void wait_for_services();

  void exchange(const SampleExchange& sample, std::vector<CommandSlot>& commands) override;
  const std::optional<corner::CornerStateOut>& state(int corner) const override {
    return states_[static_cast<std::size_t>(corner)];
  }
  void take_fault_reports(std::vector<std::pair<int, diagnosis::CornerFaultReport>>& out) override;
  void take_vehicle_faults(std::vector<supervisor::VehicleFault>& out) override;
  const std::vector<supervisor::VehicleFault>& vehicle_faults() const override { return latest_vehicle_faults_; }
  void finish() override;

  // Loop timing and bad input, for the report.
  report::LoopReport loop_report() const;
  // Share of the commands so far that came within their sample period (cheap).
  double within_period_share() const {
    return published_ == 0 ? 0.0 : static_cast<double>(within_period_) / static_cast<double>(published_);
  }

 private:
  int corner_of(const std::string& id) const;
  void drain(std::uint64_t sequence, std::int64_t time_ns, std::vector<CommandSlot>& commands,
             std::chrono::steady_clock::time_point published_at);
  bool all_answered(const SampleExchange& sample, const std::vector<CommandSlot>& commands, bool need_supervisor) const;
  // Who did not answer a sample: "corner RL, supervisor (2 of 4 commands)".
  std::string not_answered(const SampleExchange& sample, const std::vector<CommandSlot>& commands,
                           bool need_supervisor) const;
  bool stopping() const { return options_.stop != nullptr && options_.stop->load(); }

  config::VehicleConfig vehicle_;
  DdsLinkOptions options_;
  std::vector<std::string> corner_ids_;
  std::uint64_t supervisor_every_;
  std::chrono::nanoseconds period_;

  // Participants seen, by name, for "who is missing" at start-up (set by
  // the participant's listener; declared first, so it outlives it).
  std::mutex seen_mutex_;
  std::multiset<std::string> seen_names_;  // participants on the bus, by name (several monitors, recorders)
  static constexpr std::chrono::milliseconds kRecorderMatchWait{3000};
  std::unique_ptr<dds::Participant> participant_;
  dds::Wakeup wakeup_;
  std::atomic<bool> health_ready_{true};
  std::atomic<bool> states_ready_{true}, faults_ready_{true}, supervisor_ready_{true};
  std::vector<std::unique_ptr<dds::TopicWriter<SensorSample>>> samples_;  // per corner (its partition)
  std::unique_ptr<dds::TopicWriter<VehicleMotion>> motion_;
  std::unique_ptr<dds::TopicReader<DamperCommand>> commands_;
  // Commands are taken where they arrive (the reader's delivering thread)
  // and stamped there, so whether one came within its period does not
  // depend on when this thread looks. In real time the delivering thread
  // wakes this one only once every corner has answered the sample it waits
  // for (one wake-up a period instead of one per command: two cores).
  struct ArrivedCommand {
    DamperCommand message;
    dds::SampleMeta meta;
    std::chrono::steady_clock::time_point taken_at;
  };
  void take_commands();
  // A corner's fault report from the writer of its followed participant:
  // passed on unless its counter is older than that writer's last.
  void accept_fault(std::size_t corner, const bus::WriterId& writer, std::uint64_t counter,
                    diagnosis::CornerFaultReport report);
  void accept_command(const ArrivedCommand& arrived, std::uint64_t sequence, std::int64_t time_ns,
                      std::vector<CommandSlot>& commands, std::chrono::steady_clock::time_point published_at);
  std::atomic<bool> commands_open_{false};  // the reader exists: its thread may take
  std::mutex inbox_mutex_;
  std::vector<ArrivedCommand> inbox_, inbox_taken_;
  std::atomic<std::uint64_t> awaited_sequence_{0};
  std::atomic<int> awaited_answers_{0}, answers_arrived_{0};
  std::unique_ptr<dds::TopicReader<CornerState>> states_reader_;
  std::unique_ptr<dds::TopicReader<CornerFault>> faults_reader_;
  std::unique_ptr<dds::TopicReader<SupervisorCommand>> supervisor_;
  std::unique_ptr<dds::TopicReader<VehicleFaultState>> health_reader_;
  std::vector<supervisor::VehicleFault> vehicle_faults_, latest_vehicle_faults_;

  std::vector<std::optional<corner::CornerStateOut>> states_;
  std::vector<std::uint64_t> last_fault_counter_;
  std::vector<std::pair<int, diagnosis::CornerFaultReport>> fault_reports_;
  std::vector<std::uint64_t> last_command_counter_;
  // Per corner: the DamperCommand writer followed (the corner's service;
  // a second writer is refused), and the participant of the CornerFault
  // writer whose counters last_fault_counter_ holds.
  std::vector<bus::WriterFollower> command_writers_;
  std::vector<bus::WriterId> fault_writers_;
  // Per corner: reports of a participant not followed yet (a restarted
  // corner's first), passed on once it is.
  std::vector<bus::ReportsByWriter<diagnosis::CornerFaultReport>> kept_faults_;
  std::uint64_t foreign_commands_ = 0, foreign_faults_ = 0;
  int supervisor_answers_ = 0;  // commands of the current tick
  std::int64_t supervisor_tick_ns_ = -1;
  std::uint64_t motion_counter_ = 0;
  std::uint64_t last_sequence_ = 0;
  std::int64_t last_time_ns_ = 0;

  // Real time.
  std::chrono::steady_clock::time_point start_{};
  LatencyHistogram latencies_us_;
  // Sample written -> its command taken by this (the vehicle's) thread,
  // every answered command, late ones too: the figure that includes the
  // wake-up, as dds_pingpong's round trip does. The write times of the
  // last kWrittenRing samples, by sequence.
  static constexpr std::size_t kWrittenRing = 256;
  std::vector<std::chrono::steady_clock::time_point> written_at_ =
      std::vector<std::chrono::steady_clock::time_point>(kWrittenRing);
  LatencyHistogram taken_latencies_us_;
  std::uint64_t published_ = 0, answered_ = 0, within_period_ = 0, late_ = 0, stale_ = 0, rejected_ = 0;
  struct CornerLoop {
    std::uint64_t samples = 0, answered = 0, samples_before_first_answer = 0;
    std::int64_t first_answer_ns = -1;
  };
  std::vector<CornerLoop> corner_loops_;  // per corner
  std::uint64_t overruns_ = 0, lockstep_timeouts_ = 0, clock_slips_ = 0;
  int lockstep_timeouts_in_a_row_ = 0;
  std::uint64_t first_unanswered_sequence_ = 0;  // of the timeouts in a row
  std::string first_unanswered_by_;
  std::chrono::nanoseconds clock_slip_{0};
};

}  // namespace suspension::sim
