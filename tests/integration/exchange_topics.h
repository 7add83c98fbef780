#pragma once
// What the two processes of the exchange test agree on.

#include "dds/topics.h"

#include <chrono>

namespace suspension::test {

// Reliable and keep-all both ways: nothing may be lost. A 200 ms deadline
// per instance: once the exchange stops, the reader must say which corner
// went quiet.
inline dds::TopicQos exchange_qos() {
  return dds::TopicQos::reliable(0)
      .with_lease(std::chrono::milliseconds(300))
      .with_deadline(std::chrono::milliseconds(200));
}

inline constexpr const char* kSensorTopic = "test/exchange/sensor_sample";
inline constexpr const char* kCommandTopic = "test/exchange/damper_command";

}  // namespace suspension::test
