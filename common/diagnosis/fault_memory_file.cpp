#include "diagnosis/fault_memory_file.h"

#include "files/atomic_file.h"

#include "suspension/fault_memory.pb.h"

namespace suspension::diagnosis {
namespace {

constexpr std::uint32_t kFormatVersion = 1;

void to_proto(const FreezeFrame& f, FreezeFrameRecord& p) {
  p.set_time_s(f.time_s);
  p.set_deflection_m(f.deflection_m);
  p.set_deflection_velocity_mps(f.deflection_velocity_mps);
  p.set_body_accel_mps2(f.body_accel_mps2);
  p.set_damping_command_nspm(f.damping_command_nspm);
  p.set_vehicle_speed_mps(f.vehicle_speed_mps);
  p.set_parity_residual_mps2(f.parity_residual_mps2);
  p.set_body_mass_estimate_kg(f.body_mass_estimate_kg);
  p.set_damping_estimate_nspm(f.damping_estimate_nspm);
  p.set_spring_estimate_npm(f.spring_estimate_npm);
}

FreezeFrame from_proto(const FreezeFrameRecord& p) {
  FreezeFrame f;
  const auto value = [](bool has, double v) { return has ? v : FreezeFrame::kUnknown; };
  f.time_s = value(p.has_time_s(), p.time_s());
  f.deflection_m = value(p.has_deflection_m(), p.deflection_m());
  f.deflection_velocity_mps = value(p.has_deflection_velocity_mps(), p.deflection_velocity_mps());
  f.body_accel_mps2 = value(p.has_body_accel_mps2(), p.body_accel_mps2());
  f.damping_command_nspm = value(p.has_damping_command_nspm(), p.damping_command_nspm());
  f.vehicle_speed_mps = value(p.has_vehicle_speed_mps(), p.vehicle_speed_mps());
  f.parity_residual_mps2 = value(p.has_parity_residual_mps2(), p.parity_residual_mps2());
  f.body_mass_estimate_kg = value(p.has_body_mass_estimate_kg(), p.body_mass_estimate_kg());
  f.damping_estimate_nspm = value(p.has_damping_estimate_nspm(), p.damping_estimate_nspm());
  f.spring_estimate_npm = value(p.has_spring_estimate_npm(), p.spring_estimate_npm());
  return f;
}

}  // namespace

std::string fault_memory_bytes(const FaultMemory& memory, const std::string& service) {
  FaultMemoryFile file;
  file.set_format_version(kFormatVersion);
  file.set_service(service);
  file.set_operation_cycle(memory.cycle());
  file.set_cycle_open(memory.cycle_open());
  for (const auto& r : memory.records()) {
    // Every supported code, stored or not: this cycle's bits say whether
    // its test completed, which the next start needs to close the cycle.
    auto& p = *file.add_record();
    p.set_code(r.code);
    p.set_type(r.type);
    p.set_status(r.status);
    p.set_occurrences(r.occurrences);
    p.set_first_cycle(r.first.cycle);
    p.set_first_time_s(r.first.time_s);
    p.set_last_cycle(r.last.cycle);
    p.set_last_time_s(r.last.time_s);
    p.set_passed_cycles(r.passed_cycles);
    to_proto(r.freeze_frame, *p.mutable_freeze_frame());
  }
  return file.SerializeAsString();
}

bool save_fault_memory(const FaultMemory& memory, const std::string& service, const std::string& path,
                       std::string& why) {
  return files::replace_file(path, fault_memory_bytes(memory, service), why);
}

bool load_fault_memory(FaultMemory& memory, const std::string& service, const std::string& path, std::string& why,
                       bool& missing, std::size_t& dropped) {
  dropped = 0;
  missing = false;
  const auto refuse = [&](std::string reason) {
    why = std::move(reason);
    memory.begin_cycle();
    return false;
  };
  constexpr std::uintmax_t kMaxBytes = 1u << 20;
  std::string bytes;
  if (!files::read_small_file(path, kMaxBytes, bytes, why, &missing)) {
    return refuse(missing ? "no fault memory at '" + path + "'" : why);
  }
  FaultMemoryFile file;
  if (!file.ParseFromString(bytes) || !file.has_format_version()) {
    return refuse("'" + path + "' is not a fault memory");
  }
  if (file.format_version() != kFormatVersion) {
    return refuse("'" + path + "' has format " + std::to_string(file.format_version()) + ", this build reads " +
                  std::to_string(kFormatVersion));
  }
  if (file.service() != service) {
    return refuse("'" + path + "' is the fault memory of '" + file.service() + "', not of '" + service + "'");
  }
  std::vector<DtcRecord> records;
  records.reserve(static_cast<std::size_t>(file.record_size()));
  for (const auto& p : file.record()) {
    DtcRecord r;
    r.code = p.code();
    r.type = p.type();
    if (p.status() > 0xFF) {
      ++dropped;
      continue;
    }
    r.status = static_cast<std::uint8_t>(p.status());
    r.occurrences = p.occurrences();
    r.first = {p.first_cycle(), p.first_time_s()};
    r.last = {p.last_cycle(), p.last_time_s()};
    r.passed_cycles = p.passed_cycles();
    r.freeze_frame = from_proto(p.freeze_frame());
    records.push_back(r);
  }
  const auto restored = memory.restore(file.operation_cycle(), file.cycle_open(), records);
  dropped += restored.dropped;
  memory.begin_cycle();
  return true;
}

}  // namespace suspension::diagnosis
