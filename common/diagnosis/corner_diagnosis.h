#pragma once
// One corner's fault diagnosis (section 6, Fig. 16), every sample:
//   signal checks -> parity equation (6.3) and its evaluation -> parameter
//   signature (Table 4) -> one state machine per fault type.
// Detection is by the parity residual (cheap, needs no excitation) and the
// signal checks; isolation by the signature of
// [cB, dB_compression, dB_rebound, Fgl_compression, Fgl_rebound], estimated
// in the diagnosis form mB zB'' = cB D + dB_side Ddot + Fgl_side with the
// commanded damping known (regressors.h DiagnosisModel), compared with its
// fault-free reference, plus the long-run mean of the body accelerometer
// (a body does not accelerate away: a mean that moved is an offset). Slow
// faults (damping, friction, spring) are isolated from the signature
// continuously. Bounded time, no allocation per sample.

#include "diagnosis/diagnosis_references.h"
#include "diagnosis/fault_state.h"
#include "diagnosis/parity_residual.h"
#include "diagnosis/residual_evaluator.h"
#include "diagnosis/signal_checks.h"
#include "estimation/parameter_estimator.h"
#include "estimation/regressors.h"
#include "estimation/state_variable_filter.h"

#include "suspension/vehicle_config.pb.h"

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

namespace suspension::diagnosis {

struct CornerDiagnosisParams {
  config::DiagnosisConfig config;
  int corner_index = 0;
  double dt_s = 0.001;
  double body_mass_kg = 350;
  double spring_npm = 22000;
  double nominal_damping_nspm = 1500;  // the controller's base setting
  ChannelLimits body_accel, deflection;
};

CornerDiagnosisParams corner_diagnosis_params(const config::VehicleConfig& vehicle, int corner_index,
                                              double body_mass_kg);

struct DiagnosisInputs {
  double deflection_m = 0;
  double body_accel_mps2 = 0;
  bool deflection_valid = true;
  bool body_accel_valid = true;
  bool sample_gap = false;     // samples missing before this one
  double damping_nspm = 1500;  // what the valve realises now (the corner's model of it)
  bool excited = true;         // the estimator's excitation indicator
  bool manoeuvre = false;      // braking, accelerating or cornering: parity held
  // The body mass from static deflection (the estimator's slow source);
  // NaN: unknown. A load change moves it, and the diagnosis re-learns.
  double static_body_mass_kg = std::numeric_limits<double>::quiet_NaN();
};

// The signature's relative changes against the fault-free reference.
struct Signature {
  bool valid = false;
  double spring = 0;               // cB / cB0 - 1
  double damping_compression = 0;  // dB / dB0 - 1
  double damping_rebound = 0;
  double friction_compression_n = 0;  // Fgl - Fgl0 (compression side, Fgl ~ +F0)
  double friction_rebound_n = 0;      // Fgl - Fgl0 (rebound side, Fgl ~ -F0)
  double accel_mean_mps2 = 0;         // long-run accelerometer mean - reference
};

class CornerDiagnosis {
 public:
  static constexpr std::array<config::FaultType, 14> kTypes = {config::SIGNAL_NAN,
                                                               config::SIGNAL_RANGE,
                                                               config::SIGNAL_RATE,
                                                               config::SENSOR_STUCK,
                                                               config::SAMPLE_GAP,
                                                               config::PARITY_RESIDUAL,
                                                               config::BODY_ACCEL_OFFSET,
                                                               config::BODY_ACCEL_GAIN,
                                                               config::DEFLECTION_OFFSET,
                                                               config::DEFLECTION_GAIN,
                                                               config::DAMPING_CHANGE,
                                                               config::FRICTION_INCREASE,
                                                               config::SPRING_STIFFNESS_CHANGE,
                                                               config::UNKNOWN_FAULT};

  explicit CornerDiagnosis(const CornerDiagnosisParams& params);

  // One sample; returns true when any fault changed phase.
  bool update(const DiagnosisInputs& in, double t_s);

  const std::array<FaultState, kTypes.size()>& faults() const { return faults_; }
  const FaultState& fault(config::FaultType type) const;
  // A confirmed fault asks for fail-safe damping.
  bool fail_safe() const;
  bool learned() const { return evaluator_.learned() && reference_set_; }
  // A load is settling (the deflection's mean is moving): parity held.
  bool load_settling() const { return load_settling_; }
  std::uint32_t relearns() const { return relearns_; }
  double body_mass_kg() const { return mass_kg_; }
  double residual() const { return residual_; }
  const ResidualEvaluator& evaluator() const { return evaluator_; }
  const Signature& signature() const { return signature_; }
  // The type the signature points at now (FAULT_NONE: nothing).
  config::FaultType isolated() const { return isolated_; }
  // Whether the test for `type` ran in the last sample (the fault memory's
  // "test completed"): the signal checks on every sample, the parity and
  // the signatures once learned, excited and with no load settling.
  bool tested(config::FaultType type) const;

  // What was learned of the fault-free state, for a restart: nothing until
  // the parity evaluation has learned.
  std::optional<DiagnosisReferences> save_references() const;
  // Takes references saved by a diagnosis of the same configuration: the
  // tests run at full sensitivity from the next sample on (once the
  // filters have settled: the evaluator's 0.2 s and 0.5 s). False, with the
  // reason, and nothing changed, if they do not fit; the diagnosis then
  // learns as at a first start.
  bool restore_references(const DiagnosisReferences& references, std::string& why);

 private:
  void update_signature(const DiagnosisInputs& in, double deflection_m, double t_s);
  void relearn(double body_mass_kg);
  config::FaultType classify() const;
  FaultState& state(config::FaultType type);

  CornerDiagnosisParams params_;
  ChannelCheck accel_check_, deflection_check_;
  MotionWitness accel_witness_, deflection_witness_;  // each of the other channel
  ParityResidual parity_;
  ResidualEvaluator evaluator_;
  estimation::StateVariableFilter fast_deflection_, fast_accel_;
  estimation::ModelEstimator<estimation::DiagnosisModel, true> signature_estimator_;
  std::array<FaultState, kTypes.size()> faults_;
  bool parity_tested_ = false, signature_tested_ = false;
  double residual_ = 0;
  double excitation_sq_ = 0, excitation_alpha_ = 0;
  double accel_mean_ = 0, accel_alpha_ = 0;
  // learning of the accelerometer mean and the signature reference
  double accel_mean_ref_ = 0, accel_mean_m2_ = 0, accel_mean_spread_ = 0;
  long accel_count_ = 0;
  std::uint64_t signature_updates_ = 0;
  bool reference_set_ = false;
  estimation::PhysicalEstimate reference_;
  double reference_fgl_compression_ = 0, reference_fgl_rebound_ = 0;
  Signature signature_;
  config::FaultType isolated_ = config::FAULT_NONE;
  double slow_symptom_since_s_ = -1;
  double next_signature_s_ = 0;
  // Load changes: the deflection's fast and slow means, and the mass the
  // references were learned at.
  double deflection_fast_ = 0, deflection_slow_ = 0, fast_alpha_ = 0, slow_alpha_ = 0;
  bool deflection_initialised_ = false, load_settling_ = false;
  double mass_kg_ = 0;
  std::uint32_t relearns_ = 0;
};

}  // namespace suspension::diagnosis
