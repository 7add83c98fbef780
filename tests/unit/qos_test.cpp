// The topic kinds map onto the Fast DDS policies the architecture needs
// (no participant is created here).

#include "dds/qos.h"
#include "dds/topics.h"

#include <gtest/gtest.h>

namespace suspension::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono_literals;

TEST(TopicQos, StreamIsBestEffortVolatileWithDeadline) {
  const auto qos = TopicQos::stream(2ms).with_lease(300ms);
  const auto writer = qos.writer_qos();
  const auto reader = qos.reader_qos();
  EXPECT_EQ(writer.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(reader.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(writer.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(writer.deadline().period.to_ns(), 2'000'000);
  EXPECT_EQ(reader.deadline().period.to_ns(), 2'000'000);
  EXPECT_EQ(writer.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(writer.liveliness().lease_duration.to_ns(), 300'000'000);
  EXPECT_EQ(reader.liveliness().lease_duration.to_ns(), 300'000'000);
}

TEST(TopicQos, LatchedIsReliableTransientLocalKeepLast) {
  const auto qos = TopicQos::latched(1);
  const auto writer = qos.writer_qos();
  const auto reader = qos.reader_qos();
  EXPECT_EQ(writer.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(reader.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(writer.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(writer.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(writer.history().depth, 1);
  // Repair within 100 ms rather than the 3 s default heartbeat.
  EXPECT_EQ(writer.reliable_writer_qos().times.heartbeatPeriod.to_ns(), 100'000'000);
}

TEST(TopicQos, ReliableWithDepthZeroKeepsAll) {
  EXPECT_EQ(TopicQos::reliable(0).reader_qos().history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(TopicQos::reliable(8).reader_qos().history().depth, 8);
}

TEST(TopicQos, TopicTableFollowsTheArchitecture) {
  TopicTiming timing;
  timing.sample_period = 1ms;
  timing.sample_deadline_periods = 5;
  EXPECT_EQ(Topic<SensorSample>::qos(timing).kind, TopicQos::Kind::kStream);
  EXPECT_EQ(Topic<SensorSample>::qos(timing).deadline, std::chrono::nanoseconds(5ms));
  EXPECT_EQ(Topic<DamperCommand>::qos(timing).kind, TopicQos::Kind::kStream);
  EXPECT_EQ(Topic<CornerFault>::qos(timing).kind, TopicQos::Kind::kLatched);
  EXPECT_EQ(Topic<VehicleFaultState>::qos(timing).kind, TopicQos::Kind::kLatched);
  EXPECT_STREQ(Topic<SensorSample>::name, "suspension/sensor_sample");
}

}  // namespace
}  // namespace suspension::dds
