#pragma once
// The vehicle-level accelerometer check (section 6, analytic redundancy
// across corners): the body accelerometers of all corners sit on one rigid
// body, so with N >= 4 of them N - 3 combinations of their readings are
// zero whatever the body does (control/body_modes.h). The check reads all
// of them, as the redundant part of the readings in corner coordinates
// (its norm is theirs): a faulty sensor k shows in it as its error times
// column k of the projector N N^T. (The first combination alone did not
// see the middle axle of a six-wheeler.)
//
// Detection: the redundant part, low-passed (time constant), its norm and
// its RMS over ten time constants (a gain error is zero-mean: it shows in
// the RMS, not the mean), against the larger of a floor and
// threshold_sigma times its spread learned over the fault-free learning
// period, but never above max_threshold (a fault present from the start
// must not become the reference); debounced by the fault state machine.
// The redundant part cannot say which sensor by itself (four corners, one
// relation), so isolation uses what the faulty sensor's error looks like,
// from the onset:
// - an offset d moves that sensor's mean by d, while a body's acceleration
//   averages out (its velocity stays bounded): the corner whose mean since
//   the onset stands out;
// - a gain error g puts g a_k(t) along corner k's column, the waveform of
//   the faulty sensor itself: the corner whose reading correlates (about
//   the means) clearly best with the redundant part along its own column.
// Both are tried at every tick from isolate_after_s on: the longer the
// window, the closer a healthy sensor's mean is to zero.
// Until then the corner's own residuals may name it (the supervisor's hint).
// Bounded time, no allocation per sample.

#include "diagnosis/fault_report.h"
#include "diagnosis/fault_state.h"

#include <cmath>
#include "suspension/supervisor_snapshot.pb.h"

#include <cstdint>
#include <string>
#include <vector>

namespace suspension::supervisor {

struct AccelConsistencyParams {
  bool enabled = true;  // diagnosis.enabled
  double dt_s = 0.001;
  double time_constant_s = 0.02;
  double floor_mps2 = 0.05;
  // Learning raises the threshold at most to this (the model-uncertainty
  // budget over the floor, which is the nominal rigid body's).
  double max_threshold_mps2 = 0.1;
  double learn_period_s = 30;
  double threshold_sigma = 6;
  double confirm_time_s = 0.02;
  double heal_time_s = 5;
  // Isolation: not before this long after the onset; a mean stands out when
  // it is this many times the next one and over twice the floor, a
  // correlation when it is at least 0.8 and this much above the next.
  double isolate_after_s = 0.5;
  // Per corner, the share of its reading that is redundant
  // (control::BodyModes::redundant_share); 0 for a corner not given one.
  std::vector<double> redundant_share;
  double mean_ratio = 3;
  double correlation_margin = 0.15;
};

class AccelConsistencyCheck {
 public:
  AccelConsistencyCheck(const AccelConsistencyParams& params, int corners);

  // One sample with every accelerometer usable: the redundant part of the
  // readings per corner (control::BodyModes::redundant_part) and each
  // corner's reading.
  void observe(const double* redundant_mps2, const double* accel_mps2, double t_s);
  // At a supervisor tick; `hint` a corner whose own diagnosis suspects its
  // accelerometer (-1: none). Returns true when anything changed. A tick
  // with no sample observed since the last (a corner's samples missing or
  // invalid) changes nothing: the residual is as old as the last sample,
  // no evidence for or against a fault.
  bool evaluate(double t_s, int hint);

  // The filtered redundant part's norm (every combination's).
  double residual_mps2() const { return residual_; }
  double residual_rms_mps2() const { return std::sqrt(mean_square_); }
  double threshold_mps2() const { return threshold_; }
  bool learned() const { return learned_s_ >= params_.learn_period_s; }
  const diagnosis::FaultState& fault() const { return fault_; }
  // After isolation: which corner and what (BODY_ACCEL_OFFSET / _GAIN, or
  // ACCEL_CONSISTENCY when only a hint named the corner); -1 / FAULT_NONE before.
  int corner() const { return corner_; }
  config::FaultType kind() const { return kind_; }
  double isolated_at_s() const { return isolated_at_s_; }
  // The corner whose accelerometer is known faulty now (confirmed and
  // isolated as offset or gain), else -1: what the supervisor reacts to.
  int faulty_corner() const { return fault_.active() && isolated() ? corner_ : -1; }
  // The entries the supervisor lists for it (VehicleFaultState): the
  // detection (at its corner once known, else the vehicle) and, once
  // isolated, the fault it was isolated as. Appended to `out`.
  void append_entries(std::vector<std::pair<int, diagnosis::FaultEntry>>& out) const;

  // The learned threshold, for a restart: false (nothing written) until
  // learned. A restored one is used as learned, from the next sample on;
  // false with the reason, and nothing changed, if it does not fit.
  bool save_references(AccelConsistencyReferences& out) const;
  bool restore_references(const AccelConsistencyReferences& references, std::string& why);

 private:
  bool isolated() const { return kind_ == config::BODY_ACCEL_OFFSET || kind_ == config::BODY_ACCEL_GAIN; }
  void start_isolation(double t_s);
  void try_isolation(double t_s);

  AccelConsistencyParams params_;
  int corners_;
  double alpha_, rms_alpha_;
  double residual_ = 0, mean_square_ = 0, threshold_;
  double learned_s_ = 0, sum_sq_ = 0;
  long learned_count_ = 0;
  diagnosis::FaultState fault_;
  diagnosis::FaultState isolated_fault_;
  // Since the onset: per corner sum of readings, of readings squared and of
  // reading x combination; and of the combination squared.
  bool isolating_ = false;
  bool observed_ = false;  // a sample since the last evaluate()
  double onset_s_ = 0;
  long samples_ = 0;
  std::vector<double> sum_a_, sum_aa_, sum_ra_, sum_r_, sum_rr_;  // sum_r_: the part along each corner's error
  std::vector<double> mean_, correlation_;                        // scratch of try_isolation
  std::vector<double> filtered_;                                  // the redundant part, low-passed, per corner
  std::vector<double> column_scale_;  // 1 / sqrt(redundant_share), 0 for a corner no combination sees
  int corner_ = -1;
  config::FaultType kind_ = config::FAULT_NONE;
  double isolated_at_s_ = 0;
};

}  // namespace suspension::supervisor
