#pragma once
// The vehicle-level parity equations (section 6, analytic redundancy over
// the whole body): with every corner's D, zB'' and the damping its valve
// realises, the rigid body's three equations (heave, pitch, roll; as
// common/dynamics/full_car.cpp integrates them)
//   M zc''   = sum F_i + F0
//   Iyy th'' = sum -x_i F_i + M h (-ax + g th) + M0_pitch
//   Ixx ph'' = sum  y_i F_i + M h ( ay + g ph) + M0_roll
//   F_i = c_i D_i + F_bar_i + s_i dB_i(t) Ddot_i + Fgl_i sign(Ddot_i)
// hold up to sensor noise. A corner's quarter-car parity (6.3) cannot: its
// body point also moves with the other corners' forces and the anti-roll
// bar, about 1 m/s^2 RMS on class C (docs/diagnosis.md), fifty times the
// accelerometer's noise. Here nothing is left out, so the residual is
// small and a fault stands out in it with the pattern only that fault
// makes.
//
// Identification (the fault-free state): theta = [M, Iyy, Ixx, F0, M0_pitch,
// M0_roll, (s_i, Fgl_i) per corner] by least squares over the learning
// period, the spring and bar rates known from configuration (as (4.1) takes
// cB as known: with every force's scale free, the body's mass and the
// forces could scale together unseen); then frozen. The configuration is
// the nominal model: a corner's s_i (nominal 1) or Fgl_i (nominal: its
// configured friction) fitted outside the configured tolerance by more
// than its uncertainty is not taken, the nominal value is (a part worn
// from the start is a fault, and the tests below find it against the
// configuration, as Table 4 compares estimates with nominal values); one
// outside by less is taken at the tolerance's edge. The body's parameters
// are a load and are taken whatever they are. Residual e = (modelled
// force) - (what the body says), per row.
//
// Detection and isolation in one step (generalised likelihood ratios):
// each fault at each corner changes e along a regressor of its own,
//   deflection offset d:  e = d g_i             (g_i: unit D through spring and bar)
//   deflection gain  k:   e = k (spring, bar and damper force from D_i)
//   damping scale    a:   e = -a (damper force of corner i)
//   friction        dF:   e = -dF sign(Ddot_i) (levers of i)
//   spring scale     b:   e = -b c_i D_i       (levers of i)
// (Table 4's signatures, in the vehicle's equations). Over an exponential
// memory each hypothesis' magnitude is fitted, S/Q, and its statistic is
// T = S^2/Q, on decimated samples so that they are about independent. A
// fault is the hypothesis whose statistic is over the threshold, whose
// magnitude means something, and which explains clearly more than any
// other, than any part within its tolerance and than a load (the body's
// own mass, inertias, weight and its pitch moment moving, five
// parameters; compared by T minus a penalty per parameter). Pitch and
// roll are read above angle_highpass_hz (the road's grade and cross-slope
// turn the body unseen), so a static offset shows only in heave and in the
// deflections' warp: an offset hypothesis needs its corner's raw
// deflection to have jumped. Nothing is decided while the
// heave residual's static part still moves (a load being placed), and a
// load must have weight and mass alike; a load re-learns the references.
// The residual's own power is a symptom too, and what stays unexplained
// becomes UNKNOWN_FAULT. The statistics are read against the residual's
// noise now (never below the learned). Body-accelerometer faults are the
// accelerometer check's (accel_consistency.h): while it has a symptom the
// force balance holds. docs/diagnosis.md has the measurements behind each.
// Bounded time, no allocation per sample.

#include "diagnosis/fault_report.h"
#include "diagnosis/fault_state.h"
#include "dynamics/lag.h"
#include "estimation/stacked_tolerance_fit.h"
#include "estimation/state_variable_filter.h"
#include "estimation/vehicle_estimator.h"

#include "suspension/faults.pb.h"
#include "suspension/supervisor_snapshot.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace suspension::supervisor {

struct VehicleParityParams {
  bool enabled = true;
  // Geometry, spring and bar rates, centre-of-gravity height, sample time,
  // filters and the minimum speed (the vehicle estimator's).
  estimation::VehicleEstimatorParams model;
  // The configured body mass. Not in the equations (the fitted M carries
  // the manoeuvre moments as well as the heave, rows()); part of what the
  // saved references are checked against (configuration()).
  double nominal_body_mass_kg = 1400;
  // Each corner's valve: the demand is clamped, delayed and lagged as the
  // damper realises it. Without a demand for command_timeout_s the
  // actuator goes to its own fail-safe damping (as the vehicle's does): a
  // corner that stopped, killed or restarting, leaves its valve there.
  struct Valve {
    double damping_min_nspm = 100, damping_max_nspm = 5000;
    double time_constant_s = 0.008, dead_time_s = 0.002;
    double initial_nspm = 1500;
    double command_timeout_s = 0.02, fail_safe_nspm = 2000;
  };
  std::vector<Valve> valves;
  // Each corner's configured friction (the mean of its compression and
  // rebound friction): the nominal Fgl_i. A corner not given one has 40 N.
  std::vector<double> nominal_friction_n;
  // Each corner's tyre stiffness: the body's angle relative to the road is
  // the deflections' plus the tyres' compression under the suspension
  // forces (a lane change on the van: 3 kN per corner, 7.5 mm, 0.009 rad of
  // roll the deflections do not see). A corner not given one (0) is rigid.
  std::vector<double> tyre_stiffness_npm;
  // The corners' sensors' first-order anti-aliasing bandwidth (the lowest
  // of them): the vehicle's accelerations are delayed as the corners'
  // signals are, by that lag and by the fast filters.
  double corner_sensor_bandwidth_hz = 250;
  // Tested after learn_period_s of moving samples; identified again over
  // refine_period_s (the quiet samples since the start), tests running.
  double learn_period_s = 5;
  double refine_period_s = 30;
  double memory_s = 4;         // of the fault tests
  double decimation_s = 0.02;  // a test sample every this long (the 15 Hz filter's correlation)
  double threshold = 60;       // on T (chi-square, one degree of freedom, of decimated samples)
  double isolation_margin = 25;
  // A fault must be at least this large to be one. For a damper scale, a
  // friction and a spring rate these are also the configured tolerance
  // (diagnosis.tolerance): what learning may absorb of a part's
  // difference from its nominal value.
  double min_offset_m = 0.002;
  double min_gain = 0.08;
  double min_damping_change = 0.12;
  double min_friction_n = 40;
  double min_spring_change = 0.05;
  // A damper scale or friction fitted outside its tolerance by more than
  // this many of its standard deviations is a part outside it: refused,
  // the nominal value stays the reference. Less than that, the learning
  // period cannot tell it from a part at the tolerance's edge, which is
  // taken (Table 4's comparison of estimates with nominal values, read
  // with the estimates' uncertainty).
  double admission_sigmas = 2;
  double max_offset_m = 0.05, max_gain = 1.0, max_damping_change = 0.9, max_friction_n = 1000, max_spring_change = 0.5;
  // A deflection offset needs its step, of the same sign: a jump of the
  // raw deflection's second difference by more than this (seven times its
  // noise at 0.2 mm), at most jump_memory_s before.
  double jump_threshold_m = 0.0035;
  double jump_memory_s = 20;
  // The heave residual's 1 s mean this far from its memory's mean: a
  // static force still moving, decided once settled.
  double settling_n = 25;
  // A load is one when it moves the body's weight by this much and its
  // mass, with the same sign, by at least this share of that weight.
  double min_load_n = 150;
  double load_mass_share = 0.25;
  // The road's grade and cross-slope turn the body in ways no sensor here
  // sees (M g h th, M g h ph): the pitch and roll rows are read above this.
  double angle_highpass_hz = 0.2;
  double min_warp_spread_m = 0.0003;
  double load_settle_s = 5;  // after a load, before learning again
  // Hypotheses are compared by T minus this per parameter (a load has
  // six): the simpler explanation wins unless the richer one explains
  // clearly more.
  double penalty_per_parameter = 8;
  double noise_time_constant_s = 20;  // of the residual's level while nothing is suspected
  double detect_confirm_s = 1.0;      // a symptom must hold this long (a load takes about that to tell)
  double confirm_time_s = 1.0;        // the isolated hypothesis must hold this long
  double heal_time_s = 5;
  double unknown_after_s = 10;  // detected and not isolated this long: UNKNOWN_FAULT
  // The residual's power over the memory this many times its noise is a
  // symptom of its own, whatever explains it.
  double energy_ratio = 4;
  // After references are restored (a restart mid-drive), the filters start
  // from rest while the car is not: the body angles' complementary filter
  // starts at the angle the deflections give, and nothing is tested for
  // this long (the 15 Hz filters, the valve models and the heave settling).
  double restart_settle_s = 1.0;
  // A valve heard again after its command timeout: nothing is tested for
  // this long (the valve model, the alignment and the 15 Hz filters start
  // from where the model had it, not from where the car's valve was).
  double valve_settle_s = 0.2;
  // Samples it could not use (a corner's missing or invalid) end: the tests
  // start again after restart_settle_s, and after a gap longer than this
  // the body angles from the deflections too. (Started so after every gap,
  // 5 and 20 ms gaps of one corner at 40 s on class C at 20 m/s raised
  // VEHICLE_PARITY in 10 of 112 runs, against 0 with the angles going on;
  // after 0.1 s gaps, 1 of 28 against 7.)
  double angle_restart_gap_s = 0.05;
};

// From the vehicle's configuration (supervisor_core.cpp): its geometry,
// springs, bars and valves; off unless every corner has a semi-active
// damper and a fixed spring (an active actuator's force it does not know).
VehicleParityParams vehicle_parity_params(const config::VehicleConfig& vehicle);

// Fault kinds the vehicle parity tells apart, per corner.
enum class ParityKind : int { kDeflectionOffset, kDeflectionGain, kDamping, kFriction, kSpring };
inline constexpr int kParityKinds = 5;
config::FaultType fault_type(ParityKind kind);

// Where a constant force pattern [F, M_pitch, M_roll] would act as one
// weight: F = w, M_pitch = -x w, M_roll = y w.

// The body's angle against gravity, for the gravity terms M g h th and
// M g h ph: the angle relative to the wheels (from D) is right on average,
// the doubly integrated angular acceleration is right above the crossover;
// the complementary pair
//   y = (tau^2 s^2 angle + (1 + 2 tau s) relative) / (1 + tau s)^2
// takes each where it is right (a road's own pitch and roll, which the
// deflections do not see, are up to 0.02 rad on class D).
class ComplementaryAngle {
 public:
  ComplementaryAngle() = default;
  ComplementaryAngle(double tau_s, double dt_s) : tau_(tau_s), dt_(dt_s) {}
  // At rest at `relative_angle`: what step() converges to for a constant
  // relative angle and no angular acceleration.
  void reset(double relative_angle) {
    a_[0] = relative_angle;
    a_[1] = 0;
    b_[0] = 2.0 * tau_ * relative_angle;
    b_[1] = 0;
  }
  double step(double angular_accel, double relative_angle) {
    // (1 + tau s)^2 x = w, twice: x_a from w = tau^2 a + r, x_b from 2 tau r
    // (read as its derivative).
    const double w = tau_ * tau_ * angular_accel + relative_angle;
    advance(a_, w);
    advance(b_, 2.0 * tau_ * relative_angle);
    return a_[0] + b_[1];
  }

 private:
  void advance(double* x, double w) const {
    const double acc = (w - x[0] - 2.0 * tau_ * x[1]) / (tau_ * tau_);
    x[1] += dt_ * acc;
    x[0] += dt_ * x[1];
  }
  double tau_ = 1.0, dt_ = 0.001;
  double a_[2] = {0, 0}, b_[2] = {0, 0};
};

// First-order high-pass, x - (its low-pass), at the rate it is stepped.
class HighPass {
 public:
  HighPass() = default;
  HighPass(double corner_hz, double dt_s) : alpha_(1.0 - std::exp(-2.0 * 3.141592653589793 * corner_hz * dt_s)) {}
  double step(double x) {
    low_ += alpha_ * (x - low_);
    return x - low_;
  }
  // As if x had always been the input: its output starts at 0.
  void prime(double x) { low_ = x; }

 private:
  double alpha_ = 1.0, low_ = 0.0;
};

class VehicleParity {
 public:
  explicit VehicleParity(const VehicleParityParams& params);

  // One sample of every corner (configuration order): body accelerations,
  // deflections, the damping each corner's valve was last told, and the
  // manoeuvre (VehicleMotion). `hold`: the inputs are not to be trusted
  // (the accelerometer check has a symptom, a corner is in fail-safe or
  // lost): no learning, no test, and a confirmed fault stays as it is.
  void observe(const double* body_accel_mps2, const double* deflection_m, const double* damping_demand_nspm,
               double longitudinal_accel_mps2, double lateral_accel_mps2, double speed_mps, bool hold, double t_s);
  // A corner whose body accelerometer is known faulty (the accelerometer
  // check isolated it), -1 for none: from the next sample the body's
  // accelerations come from the others, and the force balance goes on
  // testing the parts (held instead, a worn damper beside a faulty
  // accelerometer was never found). Ignored with three corners.
  void set_faulty_accelerometer(int corner) { faulty_accel_corner_ = corner; }
  // At a supervisor tick: the fault states. Returns true when anything changed.
  bool evaluate(double t_s);

  bool enabled() const { return params_.enabled; }
  const VehicleParityParams& params() const { return params_; }
  bool learned() const { return learned_; }
  // Whether a part the tests have not named is known sound now: learned,
  // tested within the last five test samples (moving, not held, no static
  // force still moving), the tests' memory (memory_s) filled since they
  // last started, and nothing suspected that no isolation explains. Only
  // then a fault memory counts a part's test as passed: the seconds after
  // a restart, while the memory fills again, are no pass (a worn damper
  // restored as confirmed passed there and was counted twice).
  bool conclusive() const;
  std::uint32_t relearns() const { return relearns_; }
  // Residual at the last test: heave (N), pitch and roll (N m).
  const Eigen::Vector3d& residual() const { return residual_; }
  // The body and damper parameters identified for the fault-free state.
  const Eigen::VectorXd& reference() const { return theta_; }
  // Their standard deviations as the last identification fitted them (the
  // samples' correlation counted; 0 after a restore).
  const Eigen::VectorXd& reference_standard_deviation() const { return theta_sd_; }
  // A corner parameter the last identification (or restore) fitted outside
  // its tolerance by more than admission_sigmas and replaced by its
  // nominal value.
  struct Refusal {
    int corner = -1;
    ParityKind kind = ParityKind::kDamping;         // kDamping (a scale) or kFriction (N)
    double fitted = 0, nominal = 0, tolerance = 0;  // tolerance: as diagnosis.tolerance gives it
    double standard_deviation = 0;                  // of the fit (0: restored)
  };
  const std::vector<Refusal>& refusals() const { return refusals_; }
  // The parameters it fitted outside their tolerance by less than
  // admission_sigmas and took at the tolerance's edge instead.
  const std::vector<Refusal>& taken_at_edge() const { return taken_at_edge_; }
  // How many times the references were identified (or restored): each
  // time refusals() and taken_at_edge() are new.
  std::uint32_t identifications() const { return identifications_; }
  // Why the tests last started again, and how often they have (the node
  // logs it: a force balance that decides nothing for a while says why).
  // An outside hold is the supervisor's (a corner out, an accelerometer
  // suspected) or samples it could not use (a corner's missing beyond the
  // supervisor's holds, or invalid).
  enum class RestartCause { kOutsideHoldOver, kSamplesBack, kAccelerometersChanged };
  struct TestRestarts {
    std::uint32_t count = 0;
    RestartCause last_cause = RestartCause::kOutsideHoldOver;
    double last_at_s = -1;
    double last_hold_s = 0;        // how long what held them lasted (0: not a hold)
    double tests_from_s = 0;       // no test before this
    double conclusive_from_s = 0;  // conclusive() from this: the tests' memory full again
  };
  const TestRestarts& test_restarts() const { return restarts_; }

  const diagnosis::FaultState& fault() const { return fault_; }
  // After isolation: the corner and what, else -1 / FAULT_NONE.
  int corner() const { return corner_; }
  config::FaultType kind() const { return corner_ >= 0 ? fault_type(kind_) : config::FAULT_NONE; }
  // A second fault, isolated at another corner while the first stands
  // (two faults at once): its corner and what, else -1 / FAULT_NONE.
  int second_corner() const { return corner2_; }
  config::FaultType second_kind() const { return corner2_ >= 0 ? fault_type(kind2_) : config::FAULT_NONE; }
  // The corners whose deflection sensor is known faulty (fail-safe), -1
  // where none: the first isolation's, the second's.
  std::array<int, 2> faulty_sensor_corners() const;
  // Entries for VehicleFaultState, appended to `out` (as accel_consistency.h).
  void append_entries(std::vector<std::pair<int, diagnosis::FaultEntry>>& out) const;

  // What was identified of the fault-free vehicle, for a restart: false
  // (nothing written) until learned.
  bool save_references(ForceBalanceReferences& out) const;
  // References saved by a force balance of the same configuration: tested
  // from the next decimated sample on, as just after learning. False, with
  // the reason, and nothing changed, if they do not fit.
  bool restore_references(const ForceBalanceReferences& references, std::string& why);

 private:
  // What the references depend on, in a fixed order (save and compare).
  std::vector<double> configuration() const;
  static constexpr int kBody = 6, kPerCorner = 2;
  static constexpr int kLoad = 5;            // M, Iyy, Ixx, F0, M0_pitch
  using Row4 = Eigen::Matrix<double, 4, 1>;  // heave, pitch, roll (high-passed), warp
  int hypothesis(int corner, ParityKind kind) const { return corner * kParityKinds + static_cast<int>(kind); }
  void rows(const Eigen::Vector3d& modal_accel, Eigen::Matrix<double, 3, Eigen::Dynamic>& phi,
            Eigen::Vector3d& y) const;
  void learn(const Eigen::Matrix<double, 3, Eigen::Dynamic>& phi, const Eigen::Vector3d& y);
  // Replaces in theta_ each corner parameter outside its tolerance by its
  // nominal value, listing what it replaced in refusals_ (admit: one).
  void admit_nominal();
  void admit(int corner, ParityKind kind, Eigen::Index k, double nominal, double tolerance);
  // Solves the normal equations learned so far: the references, the
  // noise levels. `last`: no refinement follows.
  void identify(bool last);
  // One test of the learned model, every test period: the rows the tests
  // read and their noise; each fault hypothesis' likelihood ratio; the
  // load's; then what they say (a fault candidate, a load, a symptom).
  struct TestRows {
    Row4 e, w, we;                                     // the rows, their weights (inverse learned noise), weighted rows
    double noise_ratio = 1;                            // the noise now over the learned noise, at least 1
    Eigen::Vector3d energy = Eigen::Vector3d::Zero();  // the residual's power over the memory, per row
    Eigen::Vector3d energy_noise = Eigen::Vector3d::Ones();  // what it is read against, per row
  };
  struct HypothesisScores {
    double best = -1e300, second = -1e300;  // statistic less its penalty
    int hypothesis = -1;                    // of the best significant one (-1: none)
    bool any = false;                       // some hypothesis is significant
    double within_tolerance = -1e300;       // the best score of a magnitude within its part's tolerance
    // The residual's power against its noise (the largest row's ratio)
    // left by the part within its tolerance that leaves the least, or all
    // of it.
    double energy_ratio_left = 0;
  };
  // A fault explains clearly more (isolation_margin) than any part within
  // its tolerance does, and than the other springs within theirs
  // together, or it is none: `scores` without its hypothesis. After the
  // cross products are updated.
  void against_tolerance(HypothesisScores& scores, double noise_ratio);
  bool beyond_other_springs(int best, double best_score, double noise_ratio);
  struct LoadScore {
    double score = 0;
    bool significant = false;
  };
  void test();
  TestRows test_rows();
  HypothesisScores score_hypotheses(const TestRows& rows);
  // With a fault isolated: each hypothesis at another corner fitted
  // together with it (its pattern and the isolated one's, jointly), so
  // that a second fault is not hidden behind the first, nor the first's
  // fit taken for a second.
  HypothesisScores score_second(const TestRows& rows);
  // A hypothesis' magnitude can mean what it says (below its maximum; an
  // offset only with its step).
  bool admissible(int corner, ParityKind kind, double magnitude) const;
  LoadScore score_load(const TestRows& rows);
  void decide(const HypothesisScores& faults, const LoadScore& load);
  void decide_second(const HypothesisScores& second);
  void start_learning();
  // The tests' memories (hypotheses, load, energy, their filters) empty.
  // `prime`: the slow parts the filters remove start from the next test's
  // values, not from 0 (a change of the accelerometers used, whose residual
  // has its slow part already: from 0 it passed, 290 N m of roll decaying
  // over seconds, and raised VEHICLE_PARITY).
  void reset_tests(bool prime = false);
  // Nothing tested this sample: a confirmed fault stays, a suspicion is
  // withdrawn (evaluate()).
  void hold_tests();
  // No test before t_s (a restore, an accelerometer left out, a valve heard
  // again); with the tests' memory started again, nothing conclusive
  // before it has filled once more.
  void resume_tests_at(double t_s, bool memory_restarts);
  // The tests' memories emptied and primed, no test for restart_settle_s
  // and nothing conclusive until the memory has filled again: what held
  // them from outside is over, or the accelerometers used changed.
  void restart_tests(double t_s, RestartCause cause, double hold_s);
  bool prime_ = false;        // the next test primes the filters reset_tests emptied
  bool prime_heave_ = false;  // and the heave's settling filters, at its residual

  VehicleParityParams params_;
  int n_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> levers_;  // 3 x N: 1, -x_i, y_i
  Eigen::Matrix<double, 3, Eigen::Dynamic> accel_fit_;
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> accel_fit_without_;  // per corner: without its accelerometer
  int faulty_accel_corner_ = -1;
  int fit_without_in_use_ = -1;  // the accelerometer the last sample's fit left out
  const Eigen::Matrix<double, 3, Eigen::Dynamic>& fit_for(int without) const {
    return accel_fit_without_[static_cast<std::size_t>(without)];
  }
  Eigen::Matrix<double, 3, Eigen::Dynamic> offset_pattern_;  // g_i per unit D
  std::vector<dynamics::DeadTime> valve_delay_;
  std::vector<dynamics::FirstOrderLag> valve_lag_;
  // Per corner: the last demand heard, and how long none has come since.
  std::vector<double> last_demand_nspm_, demand_unheard_s_;
  std::vector<dynamics::DeadTime> align_;  // the realised damping, as old as the filtered Ddot
  std::vector<estimation::StateVariableFilter> fast_deflection_, fast_accel_;
  // ax, ay through the corner sensors' lag and the fast filter, so that the
  // manoeuvre's moments are as old as the corners' signals.
  std::array<dynamics::FirstOrderLag, 2> motion_sensor_lag_;
  std::array<estimation::StateVariableFilter, 2> fast_motion_;
  // Per corner, filtered: D, dB(t) Ddot, sign(Ddot), zB''; and ax, ay.
  std::vector<estimation::StateVariableFilter> filters_;
  Eigen::VectorXd d_, damper_, sign_, accel_, spring_force_;
  Eigen::VectorXd raw_force_;        // angles_from_raw_: of the raw deflections (allocated once)
  Eigen::VectorXd tyre_compliance_;  // per corner: 1 / tyre stiffness, m/N (0: rigid)
  Eigen::VectorXd to_road_;          // per corner: D plus the tyre's compression, the body to the road
  ComplementaryAngle pitch_, roll_;
  std::vector<ComplementaryAngle> pitch_without_, roll_without_;  // per corner: without its accelerometer
  double pitch_rad_ = 0, roll_rad_ = 0;
  double ax_ = 0, ay_ = 0;
  // Learning: normal equations of each row, weighed together at the end.
  Eigen::Vector3d row_weight_ = Eigen::Vector3d::Ones(), yy_ = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, Eigen::Dynamic, 3> rhs_rows_;
  std::vector<Eigen::MatrixXd> normal_rows_;
  Eigen::VectorXd theta_;
  Eigen::VectorXd theta_sd_;  // its standard deviations, as the last identification had them (0: restored)
  std::vector<Refusal> refusals_, taken_at_edge_;
  std::uint32_t identifications_ = 0;
  Row4 noise_var_ = Row4::Ones();
  long learned_count_ = 0;
  bool learned_ = false;
  bool refining_ = false;  // identified once, learning on to refine_period_s
  std::uint32_t relearns_ = 0;
  Eigen::Matrix<double, 3, Eigen::Dynamic> phi_;
  Eigen::VectorXd row_;
  Eigen::Vector3d y_ = Eigen::Vector3d::Zero(), residual_ = Eigen::Vector3d::Zero();
  // Tests.
  double next_test_s_ = 0, lambda_ = 1;
  std::vector<double> s_, q_;  // per hypothesis
  // Per hypothesis (a column) and row: the pattern times the residual and
  // the pattern squared, over the memory, for the power its fit leaves.
  Eigen::Matrix<double, 3, Eigen::Dynamic> row_s_, row_q_;
  // Each hypothesis' pattern at this test (4 x H) and the weighted cross
  // products of every two over the memory (H x H; q_ is its diagonal).
  Eigen::MatrixXd patterns_, cross_;
  // The springs stacked within their tolerance, over the memory
  // (beyond_other_springs()): their cross products, their tolerances.
  estimation::StackedToleranceFit stacked_fit_;
  Eigen::MatrixXd stacked_cross_;
  Eigen::VectorXd stacked_s_, stacked_tolerance_;
  Eigen::Matrix<double, kLoad, 1> load_s_ = Eigen::Matrix<double, kLoad, 1>::Zero();
  Eigen::Matrix<double, kLoad, kLoad> load_q_ = Eigen::Matrix<double, kLoad, kLoad>::Zero();
  Row4 noise_now_ = Row4::Zero();
  // The roll row's slow part removed, for the residual, each hypothesis and
  // the load's columns; the deflections' warp (the combination no rigid
  // body motion makes) and its learned mean and spread.
  HighPass roll_residual_, pitch_residual_;
  std::vector<HighPass> roll_pattern_, pitch_pattern_;
  std::array<HighPass, kLoad> roll_load_, pitch_load_;
  struct Jump {
    double at_s = -1e9, size_m = 0;
    double last_m = 0, last_step_m = 0;
    bool have_last = false;
  };
  std::vector<Jump> jumps_;
  double heave_fast_ = 0, heave_slow_ = 0, settle_fast_alpha_ = 0, settle_slow_alpha_ = 0;
  bool settling_ = false;
  Eigen::VectorXd warp_weights_;
  double warp_ = 0, warp_mean_ = 0, warp_sum_ = 0, warp_sum_sq_ = 0;
  double noise_alpha_ = 0;
  Eigen::Vector3d energy_ = Eigen::Vector3d::Zero();
  double learn_from_s_ = 0;  // a load settles before the references are learned again
  // References restored, or samples it could not use: the next sample
  // starts the body angles from the raw deflections.
  bool angles_from_raw_ = false;
  double test_from_s_ = 0;  // after a restore: no test before
  // The tests' memory full from then on (conclusive()); when the last ran.
  double conclusive_from_s_ = 0, last_test_s_ = -1;
  bool symptom_ = false, candidate_ = false;
  bool held_ = false;                 // the last sample was held: nothing tested
  bool held_outside_ = false;         // by what observe() was told (not a valve unheard)
  double unobserved_since_s_ = -1;    // the first of the samples it could not use; -1: none
  double held_outside_since_s_ = -1;  // when the outside hold began
  bool held_for_samples_ = false;     // samples it could not use were part of it
  TestRestarts restarts_;
  bool quiet_ = true;  // the last test saw nothing: the noise level may learn
  int candidate_corner_ = -1;
  ParityKind candidate_kind_ = ParityKind::kDeflectionOffset;
  double candidate_since_s_ = -1;
  // The second fault's candidate, as the first's.
  bool symptom2_ = false, candidate2_ = false;
  int candidate2_corner_ = -1;
  ParityKind candidate2_kind_ = ParityKind::kDeflectionOffset;
  double candidate2_since_s_ = -1;
  // Fault states.
  diagnosis::FaultState fault_, isolated_fault_, unknown_fault_, second_fault_;
  int corner_ = -1, corner2_ = -1;
  ParityKind kind_ = ParityKind::kDeflectionOffset, kind2_ = ParityKind::kDeflectionOffset;
  double t_s_ = 0;
};

}  // namespace suspension::supervisor
