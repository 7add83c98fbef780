// Topic types <-> the cores' values (services/messages): what a receiver
// takes, drops or refuses, one refusal at a time, for every message with a
// content check (VehicleMotion, DamperCommand, SupervisorCommand, the
// fault topics and the clear requests).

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

// Each content check of a DamperCommand: over DDS the vehicle refuses a
// second writer before it reads the content (common/bus), so the checks a
// corner's own bad command meets are tested here, one refusal at a time.
DamperCommand good_damper_command() {
  DamperCommand c;
  c.corner_id("FL");
  c.counter(7);
  c.answers_sequence(42);
  c.answers_sample_time_ns(41'000'000);
  c.mode(ACTUATOR_NORMAL);
  c.damping_demand_nspm(1500);
  c.valve_current_a(std::nan(""));
  c.active_force_n(std::nan(""));
  c.spring_stiffness_demand_npm(std::nan(""));
  return c;
}

TEST(DamperCommandWire, AGoodCommandIsTaken) {
  corner::ActuatorCommand out;
  std::string why;
  ASSERT_TRUE(messages::from_wire(good_damper_command(), out, why)) << why;
  EXPECT_EQ(out.answers_sequence, 42u);
  EXPECT_EQ(out.damping_demand_nspm, 1500);
}

TEST(DamperCommandWire, EachBadFieldIsRefusedAndNamed) {
  struct Case {
    void (*spoil)(DamperCommand&);
    const char* why;
  };
  const Case cases[] = {
      {[](DamperCommand& c) { c.damping_demand_nspm(std::nan("")); }, "is not a damping"},
      {[](DamperCommand& c) { c.damping_demand_nspm(-100); }, "is not a damping"},
      {[](DamperCommand& c) { c.damping_demand_nspm(std::numeric_limits<double>::infinity()); }, "is not a damping"},
      {[](DamperCommand& c) { c.valve_current_a(std::numeric_limits<double>::infinity()); }, "valve current"},
      {[](DamperCommand& c) { c.active_force_n(-std::numeric_limits<double>::infinity()); }, "active force"},
      {[](DamperCommand& c) { c.spring_stiffness_demand_npm(-2e4); }, "is not a stiffness"},
      {[](DamperCommand& c) { c.spring_stiffness_demand_npm(std::numeric_limits<double>::infinity()); },
       "is not a stiffness"},
  };
  for (const auto& c : cases) {
    DamperCommand m = good_damper_command();
    c.spoil(m);
    corner::ActuatorCommand out;
    std::string why;
    EXPECT_FALSE(messages::from_wire(m, out, why)) << c.why;
    EXPECT_NE(why.find(c.why), std::string::npos) << why;
  }
}

TEST(SupervisorCommandWire, ANonFiniteForceOrABadFloorIsRefused) {
  SupervisorCommand c;
  c.corner_id("FL");
  c.force_demand_n(100);
  c.damping_demand_nspm(std::nan(""));  // unused floor
  corner::SupervisorDemand out;
  std::string why;
  ASSERT_TRUE(messages::from_wire(c, out, why)) << why;
  c.force_demand_n(std::numeric_limits<double>::infinity());
  EXPECT_FALSE(messages::from_wire(c, out, why));
  EXPECT_NE(why.find("force demand is not finite"), std::string::npos) << why;
  c.force_demand_n(0);
  c.damping_demand_nspm(-1);
  EXPECT_FALSE(messages::from_wire(c, out, why));
  EXPECT_NE(why.find("damping floor"), std::string::npos) << why;
}

TEST(CornerFaultWire, AnUnknownFaultTypeBecomesUnknownFaultNotItsName) {
  CornerFault f;
  f.corner_id("FL");
  ActiveFault a;
  a.fault_type(9999);
  a.fault_name(R"(FORGED","status":"HEALED)");
  f.faults().push_back(a);
  const auto report = messages::from_wire(f);
  ASSERT_EQ(report.faults.size(), 1u);
  EXPECT_EQ(report.faults[0].type, config::UNKNOWN_FAULT);
}

TEST(VehicleMotionWire, ASpeedNoCarHasRefusesTheMessageAndAnUnknownOneIsTaken) {
  for (const double speed : {200.0, -200.0, std::numeric_limits<double>::infinity()}) {
    auto wire = messages::to_wire(1, braking_in_a_bend());
    wire.speed_mps(speed);
    supervisor::VehicleMotionIn back;
    std::string why;
    EXPECT_FALSE(messages::from_wire(wire, back, why)) << speed;
    EXPECT_NE(why.find("speed"), std::string::npos) << why;
  }
  auto wire = messages::to_wire(1, braking_in_a_bend());
  wire.speed_mps(std::nan(""));  // not known to the sender: the estimator's speed gate stays shut
  supervisor::VehicleMotionIn back;
  std::string why;
  EXPECT_TRUE(messages::from_wire(wire, back, why)) << why;
  EXPECT_TRUE(std::isnan(back.speed_mps));
}

TEST(CornerFaultWire, AStoredFaultOfAnUnknownTypeIsRefusedAndNamed) {
  StoredFault stored;
  stored.code(0x123456);
  stored.fault_type(9999);
  diagnosis::DtcRecord record;
  std::string why;
  EXPECT_FALSE(messages::from_wire(stored, record, why));
  EXPECT_NE(why.find(std::to_string(0x123456)), std::string::npos) << why;
  EXPECT_NE(why.find("9999"), std::string::npos) << why;

  stored.fault_type(static_cast<std::uint16_t>(config::SENSOR_STUCK));
  stored.occurrences(3);
  why.clear();
  ASSERT_TRUE(messages::from_wire(stored, record, why)) << why;
  EXPECT_EQ(record.type, config::SENSOR_STUCK);
  EXPECT_EQ(record.occurrences, 3u);
}

TEST(FaultClearWire, ARequestThatNamesNoRequesterIsRefusedAndAGoodOneCarriesEverything) {
  diagnosis::ClearRequest request;
  request.request_id = 17;
  request.target = "RL";
  request.code = 0x0307;
  diagnosis::ClearRequest back;
  std::string why;
  EXPECT_FALSE(messages::from_wire(messages::to_wire(request), back, why));
  EXPECT_NE(why.find("17"), std::string::npos) << why;

  request.requester = "tester-1";
  why.clear();
  ASSERT_TRUE(messages::from_wire(messages::to_wire(request), back, why)) << why;
  EXPECT_EQ(back.request_id, 17u);
  EXPECT_EQ(back.requester, "tester-1");
  EXPECT_EQ(back.target, "RL");
  EXPECT_EQ(back.code, 0x0307u);
}

}  // namespace
}  // namespace suspension
