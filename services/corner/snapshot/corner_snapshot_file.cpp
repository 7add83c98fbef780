#include "corner/snapshot/corner_snapshot_file.h"

#include "files/message_file.h"

namespace suspension::corner {
namespace {

template <typename Field>
void put(const std::vector<double>& values, Field& field) {
  field.Clear();
  field.Reserve(static_cast<int>(values.size()));
  for (const double v : values) field.Add(v);
}

template <typename Field>
std::vector<double> take(const Field& field) {
  return {field.begin(), field.end()};
}

// A parameter estimator's state in the message's fields (the corner's
// estimator at the top, the signature's inside the references).
void put_state(const estimation::ParameterEstimatorState& state, estimation::EstimatorSnapshot& out) {
  out.set_algorithm(state.algorithm);
  out.set_parameter_count(state.parameter_count);
  put(state.theta, *out.mutable_theta());
  put(state.matrix, *out.mutable_matrix());
  put(state.rhs, *out.mutable_rhs());
  put(state.noise_matrix, *out.mutable_noise_matrix());
  put(state.noise_rhs, *out.mutable_noise_rhs());
}

estimation::ParameterEstimatorState take_state(const estimation::EstimatorSnapshot& in) {
  estimation::ParameterEstimatorState state;
  state.algorithm = in.algorithm();
  state.parameter_count = in.parameter_count();
  state.theta = take(in.theta());
  state.matrix = take(in.matrix());
  state.rhs = take(in.rhs());
  state.noise_matrix = take(in.noise_matrix());
  state.noise_rhs = take(in.noise_rhs());
  return state;
}

void put_references(const diagnosis::DiagnosisReferences& r, estimation::DiagnosisReferences& out) {
  out.set_spring_stiffness_npm(r.spring_stiffness_npm);
  out.set_nominal_damping_nspm(r.nominal_damping_nspm);
  out.set_sample_period_s(r.sample_period_s);
  out.set_body_mass_kg(r.body_mass_kg);
  out.set_residual_mean(r.residual_mean);
  out.set_residual_mean_spread(r.residual_mean_spread);
  out.set_residual_variance(r.residual_variance);
  out.set_residual_variance_spread(r.residual_variance_spread);
  out.set_excitation_mps(r.excitation_mps);
  out.set_accel_mean_mps2(r.accel_mean_mps2);
  out.set_accel_mean_spread_mps2(r.accel_mean_spread_mps2);
  put_state(r.signature_estimator, *out.mutable_signature_estimator());
  out.set_signature_updates(r.signature_updates);
  out.set_signature_reference_set(r.signature_reference_set);
  if (r.signature_reference_set) {
    out.set_reference_spring_stiffness_npm(r.reference_spring_stiffness_npm);
    out.set_reference_damping_compression_nspm(r.reference_damping_compression_nspm);
    out.set_reference_damping_rebound_nspm(r.reference_damping_rebound_nspm);
    out.set_reference_friction_compression_n(r.reference_friction_compression_n);
    out.set_reference_friction_rebound_n(r.reference_friction_rebound_n);
  }
  out.set_relearns(r.relearns);
}

diagnosis::DiagnosisReferences take_references(const estimation::DiagnosisReferences& in) {
  diagnosis::DiagnosisReferences r;
  r.spring_stiffness_npm = in.spring_stiffness_npm();
  r.nominal_damping_nspm = in.nominal_damping_nspm();
  r.sample_period_s = in.sample_period_s();
  r.body_mass_kg = in.body_mass_kg();
  r.residual_mean = in.residual_mean();
  r.residual_mean_spread = in.residual_mean_spread();
  r.residual_variance = in.residual_variance();
  r.residual_variance_spread = in.residual_variance_spread();
  r.excitation_mps = in.excitation_mps();
  r.accel_mean_mps2 = in.accel_mean_mps2();
  r.accel_mean_spread_mps2 = in.accel_mean_spread_mps2();
  r.signature_estimator = take_state(in.signature_estimator());
  r.signature_updates = in.signature_updates();
  r.signature_reference_set = in.signature_reference_set();
  r.reference_spring_stiffness_npm = in.reference_spring_stiffness_npm();
  r.reference_damping_compression_nspm = in.reference_damping_compression_nspm();
  r.reference_damping_rebound_nspm = in.reference_damping_rebound_nspm();
  r.reference_friction_compression_n = in.reference_friction_compression_n();
  r.reference_friction_rebound_n = in.reference_friction_rebound_n();
  r.relearns = in.relearns();
  return r;
}

}  // namespace

estimation::EstimatorSnapshot to_message(const CornerSnapshot& snapshot) {
  const auto& e = snapshot.estimator;
  estimation::EstimatorSnapshot out;
  out.set_format_version(e.format_version);
  out.set_corner_id(e.corner_id);
  out.set_damper_model(e.damper_model);
  out.set_spring_stiffness_npm(e.spring_stiffness_npm);
  out.set_static_mean_deflection_m(e.static_mean_deflection_m);
  out.set_updates(e.updates);
  out.set_saved_at_s(e.saved_at_s);
  put_state(e.estimator, out);
  if (snapshot.diagnosis) put_references(*snapshot.diagnosis, *out.mutable_diagnosis());
  return out;
}

CornerSnapshot from_message(const estimation::EstimatorSnapshot& in) {
  CornerSnapshot snapshot;
  auto& e = snapshot.estimator;
  e.format_version = in.format_version();
  e.corner_id = in.corner_id();
  e.damper_model = in.damper_model();
  e.spring_stiffness_npm = in.spring_stiffness_npm();
  e.static_mean_deflection_m = in.static_mean_deflection_m();
  e.updates = in.updates();
  e.saved_at_s = in.saved_at_s();
  e.estimator = take_state(in);
  if (in.has_diagnosis()) snapshot.diagnosis = take_references(in.diagnosis());
  return snapshot;
}

bool save_snapshot(const CornerSnapshot& snapshot, const std::string& path, std::string& why) {
  return files::save_message(to_message(snapshot), path, why);
}

bool load_snapshot(const std::string& path, CornerSnapshot& snapshot, std::string& why) {
  estimation::EstimatorSnapshot message;
  if (!files::load_message(path, "estimator snapshot", message, why)) return false;
  snapshot = from_message(message);
  return true;
}

}  // namespace suspension::corner
