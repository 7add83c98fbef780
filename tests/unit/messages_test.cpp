// Topic types <-> the cores' values (services/messages): what a receiver
// takes, drops or refuses of a VehicleMotion from another domain.

#include "messages/messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace suspension {
namespace {

supervisor::VehicleMotionIn braking_in_a_bend() {
  supervisor::VehicleMotionIn m;
  m.valid = true;
  m.sample_time_ns = 1'500'000'000;
  m.speed_mps = 20;
  m.longitudinal_accel_mps2 = -4;
  m.lateral_accel_mps2 = 3;
  m.yaw_rate_radps = 0.15;
  m.steering_angle_rad = 0.02;
  m.brake_pressure_pa = 4.5e6;
  m.brake_active = true;
  return m;
}

TEST(VehicleMotionWire, CarriesTheSteeringAndTheBrakePressure) {
  supervisor::VehicleMotionIn back;
  std::string why;
  ASSERT_TRUE(messages::from_wire(messages::to_wire(7, braking_in_a_bend()), back, why));
  EXPECT_TRUE(why.empty()) << why;
  EXPECT_DOUBLE_EQ(back.steering_angle_rad, 0.02);
  EXPECT_DOUBLE_EQ(back.brake_pressure_pa, 4.5e6);
  EXPECT_TRUE(back.brake_active);
  EXPECT_DOUBLE_EQ(back.longitudinal_accel_mps2, -4);
  EXPECT_DOUBLE_EQ(back.lateral_accel_mps2, 3);
}

TEST(VehicleMotionWire, ABadSteeringOrBrakeValueIsDroppedAndTheAccelerationsTaken) {
  for (const double steering : {std::nan(""), std::numeric_limits<double>::infinity(), 1.5}) {
    auto wire = messages::to_wire(1, braking_in_a_bend());
    wire.steering_angle_rad(steering);
    supervisor::VehicleMotionIn back;
    std::string why;
    ASSERT_TRUE(messages::from_wire(wire, back, why)) << steering;
    EXPECT_NE(why.find("steering angle"), std::string::npos) << why;
    EXPECT_TRUE(std::isnan(back.steering_angle_rad));
    EXPECT_DOUBLE_EQ(back.brake_pressure_pa, 4.5e6);
    EXPECT_DOUBLE_EQ(back.lateral_accel_mps2, 3);
  }
  for (const double pressure : {std::nan(""), -1.0, 80e6}) {
    auto wire = messages::to_wire(1, braking_in_a_bend());
    wire.brake_pressure_pa(pressure);
    supervisor::VehicleMotionIn back;
    std::string why;
    ASSERT_TRUE(messages::from_wire(wire, back, why)) << pressure;
    EXPECT_NE(why.find("brake pressure"), std::string::npos) << why;
    EXPECT_TRUE(std::isnan(back.brake_pressure_pa));
    EXPECT_DOUBLE_EQ(back.steering_angle_rad, 0.02);
    EXPECT_DOUBLE_EQ(back.longitudinal_accel_mps2, -4);
  }
}

TEST(VehicleMotionWire, AnAccelerationNoCarHasRefusesTheMessage) {
  auto wire = messages::to_wire(1, braking_in_a_bend());
  wire.lateral_accel_mps2(std::nan(""));
  supervisor::VehicleMotionIn back;
  std::string why;
  EXPECT_FALSE(messages::from_wire(wire, back, why));
  EXPECT_NE(why.find("acceleration"), std::string::npos) << why;
}

}  // namespace
}  // namespace suspension
