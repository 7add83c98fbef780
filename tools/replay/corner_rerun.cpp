#include "replay/corner_rerun.h"

#include "config/vehicle_config.h"
#include "corner/core/corner_core.h"
#include "mcap/mcap_reader.h"
#include "messages/messages.h"
#include "recording/cdr.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <vector>

namespace suspension::replay {
namespace {

struct Timed {
  std::int64_t time_ns;
  corner::SupervisorDemand demand;
  corner::VehicleContext context;
};

// Equal to the bit (NaN payloads and the sign of zero included).
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

}  // namespace

RerunResult rerun_corner(const std::string& recording_path, const config::VehicleConfig& vehicle,
                         const std::string& corner_id) {
  RerunResult r;
  r.corner_id = corner_id;
  int index = -1;
  for (int i = 0; i < vehicle.corner_size(); ++i) {
    if (vehicle.corner(i).id() == corner_id) index = i;
  }
  if (index < 0) {
    r.error = "corner '" + corner_id + "' is not in the configuration '" + vehicle.name() + "'";
    return r;
  }
  std::vector<corner::SensorReading> samples;
  std::vector<Timed> demands, motions;
  std::map<std::uint64_t, DamperCommand> recorded;  // by the sequence it answers
  std::string bad;
  const auto read = mcap::read_file(recording_path, [&](const mcap::MessageView& m) {
    const std::string& topic = m.channel->topic;
    std::string why;
    if (topic == dds::Topic<SensorSample>::name) {
      SensorSample s;
      if (!recording::from_cdr(m.data, s)) bad = topic;
      if (s.corner_id() == corner_id) samples.push_back(messages::from_wire(s));
    } else if (topic == dds::Topic<SupervisorCommand>::name) {
      SupervisorCommand c;
      if (!recording::from_cdr(m.data, c)) bad = topic;
      Timed t{c.sample_time_ns(), {}, {}};
      if (c.corner_id() != corner_id) return bad.empty();
      if (messages::from_wire(c, t.demand, why)) {
        demands.push_back(t);
      } else {
        ++r.refused_inputs;
      }
    } else if (topic == dds::Topic<VehicleMotion>::name) {
      VehicleMotion v;
      if (!recording::from_cdr(m.data, v)) bad = topic;
      interfaces::VehicleMotionIn in;
      if (messages::from_wire(v, in, why)) {
        motions.push_back({in.sample_time_ns, {}, {in.speed_mps, in.longitudinal_accel_mps2, in.lateral_accel_mps2}});
      } else {
        ++r.refused_inputs;
      }
    } else if (topic == dds::Topic<DamperCommand>::name) {
      DamperCommand c;
      if (!recording::from_cdr(m.data, c)) bad = topic;
      if (c.corner_id() == corner_id) recorded.emplace(c.answers_sequence(), c);
    }
    return bad.empty();
  });
  if (!bad.empty()) {
    r.error = "'" + recording_path + "': a " + bad + " message does not decode as its type";
    return r;
  }
  if (!read.complete && read.messages == 0) {
    r.error = "'" + recording_path + "': " + read.stopped;
    return r;
  }
  if (samples.empty()) {
    r.error = "'" + recording_path + "' holds no SensorSample of corner " + corner_id;
    return r;
  }
  // In the corner's order: samples by sequence, its inputs by vehicle time.
  auto by_time = [](const Timed& a, const Timed& b) { return a.time_ns < b.time_ns; };
  std::stable_sort(samples.begin(), samples.end(),
                   [](const auto& a, const auto& b) { return a.sequence_number < b.sequence_number; });
  std::stable_sort(demands.begin(), demands.end(), by_time);
  std::stable_sort(motions.begin(), motions.end(), by_time);
  const std::int64_t supervisor_period_ns = std::llround(1e9 / vehicle.dds().supervisor_rate_hz());

  corner::CornerCore core(vehicle, index);
  std::size_t next_demand = 0, next_motion = 0;
  std::optional<Timed> demand, motion;
  for (const auto& reading : samples) {
    while (next_demand < demands.size() && demands[next_demand].time_ns < reading.sample_time_ns) {
      demand = demands[next_demand++];
    }
    while (next_motion < motions.size() && motions[next_motion].time_ns <= reading.sample_time_ns) {
      motion = motions[next_motion++];
    }
    corner::SupervisorDemand d{};
    if (demand && corner::demand_acts_on(demand->time_ns, reading.sample_time_ns, supervisor_period_ns)) {
      d = demand->demand;
    }
    const corner::ActuatorCommand got = core.step(reading, d, motion ? motion->context : corner::VehicleContext{});
    ++r.samples;
    const auto it = recorded.find(reading.sequence_number);
    if (it == recorded.end()) {
      ++r.without_recorded;
      continue;
    }
    ++r.compared;
    const DamperCommand& want = it->second;
    const std::pair<const char*, std::pair<double, double>> fields[] = {
        {"damping_demand_nspm", {want.damping_demand_nspm(), got.damping_demand_nspm}},
        {"valve_current_a", {want.valve_current_a(), got.valve_current_a}},
        {"active_force_n", {want.active_force_n(), got.active_force_n}},
        {"spring_stiffness_demand_npm", {want.spring_stiffness_demand_npm(), got.spring_stiffness_demand_npm}},
        {"mode", {static_cast<double>(want.mode()), static_cast<double>(messages::to_wire(corner_id, 0, got).mode())}},
    };
    const char* differs = nullptr;
    double recorded_value = 0, rerun_value = 0;
    for (const auto& [name, values] : fields) {
      if (!same_bits(values.first, values.second)) {
        differs = name;
        recorded_value = values.first;
        rerun_value = values.second;
        break;
      }
    }
    const double dd = std::abs(want.damping_demand_nspm() - got.damping_demand_nspm);
    if (std::isfinite(dd)) r.max_damping_difference_nspm = std::max(r.max_damping_difference_nspm, dd);
    if (differs == nullptr) {
      ++r.identical;
      continue;
    }
    ++r.differing;
    if (!r.first_difference) {
      r.first_difference =
          CommandDifference{reading.sequence_number, 1e-9 * static_cast<double>(reading.sample_time_ns), differs,
                            recorded_value, rerun_value};
    }
  }
  r.ok = true;
  return r;
}

}  // namespace suspension::replay
