#pragma once
// One estimation equation (regressors.h) with one algorithm (DSFI or RLS),
// behind a small interface so the corner can choose both from
// configuration; the per-sample work is one virtual call on fixed-size
// types.

#include "estimation/delay_line.h"
#include "estimation/dsfi.h"
#include "estimation/noise_compensation.h"
#include "estimation/regressors.h"
#include "estimation/rls.h"
#include "estimation/state_variable_filter.h"

#include "suspension/estimator_snapshot.pb.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>

namespace suspension::estimation {

class ParameterEstimator {
 public:
  virtual ~ParameterEstimator() = default;
  // Builds psi and y from the (fast-filtered) signals and passes each
  // through the regression filter; every sample, excited or not, so the
  // filters stay in step. `usable` says whether this sample may teach the
  // estimator (the damper not sticking, nothing withheld); it travels with
  // the sample through the delay line.
  virtual void filter(const RegressionSignals& signals, bool usable) = 0;
  // The sensors' white-noise variances for the samples filtered from now on
  // (the errors-in-variables compensation, when enabled): deflection, m^2,
  // and the accelerometer that gives zB'', (m/s^2)^2.
  virtual void set_noise_variances(double deflection_m2, double accel_m2ps4) = 0;
  // One estimator update with the filtered psi and y of the delay line's
  // end (the latest sample when there is no delay).
  virtual void update(double forgetting) = 0;
  // Whether the sample update() would use was flagged usable.
  virtual bool usable() const = 0;
  // From the compensated estimate when compensation is enabled and holds.
  virtual PhysicalEstimate physical() const = 0;
  // Damper force of the estimated characteristic at deflection velocity v.
  virtual double damper_force(double v) const = 0;
  virtual double condition() const = 0;
  virtual double min_information() const = 0;
  // Standard deviation of the body mass estimate, kg, given the variance of
  // the equation error.
  virtual double body_mass_std_kg(double error_variance) const = 0;
  virtual double last_error() const = 0;
  // Whether the last estimate had the noise compensated (enabled, and the
  // data informative enough for the correction to converge).
  virtual bool noise_compensated() const = 0;
  virtual void save(EstimatorSnapshot& snapshot) const = 0;
  virtual bool restore(const EstimatorSnapshot& snapshot, std::string& why) = 0;
};

// The errors-in-variables compensation (noise_compensation.h).
struct NoiseCompensationParams {
  bool enabled = false;
  // The fast state-variable filter the signals came through (D, D', D'').
  double fast_cutoff_hz = 100;
};

template <typename Model, bool kSquareRoot>
class ModelEstimator final : public ParameterEstimator {
 public:
  static constexpr int N = Model::kParams;
  using Algorithm = std::conditional_t<kSquareRoot, Dsfi<N>, Rls<N>>;

  // filter_cutoff_hz <= 0: no regression filter (psi, y used as given).
  // delay_samples > 0: update() takes the sample filtered that many
  // samples ago, so that whoever decides whether to update (the
  // excitation indicator) has seen what followed it. The line is
  // allocated here, once.
  ModelEstimator(const Model& model, double initial_covariance, double filter_cutoff_hz = 0.0, double dt_s = 0.001,
                 int delay_samples = 0, const NoiseCompensationParams& compensation = {})
      : model_(model),
        algorithm_(1.0, initial_covariance),
        line_(static_cast<std::size_t>(std::max(delay_samples, 0))),
        compensate_(compensation.enabled),
        // The moments travel with their samples, and exist only when used.
        noise_line_(compensate_ ? static_cast<std::size_t>(std::max(delay_samples, 0)) : 0) {
    if (filter_cutoff_hz > 0.0) {
      for (auto& f : psi_filters_) f = StateVariableFilter(filter_cutoff_hz, dt_s);
      y_filter_ = StateVariableFilter(filter_cutoff_hz, dt_s);
      filtered_ = true;
    }
    if (compensate_) {
      // No regression filter: each channel is its input, z = (u, 0, 0).
      compensation_ = NoiseCompensation<Model>(model, compensation.fast_cutoff_hz, dt_s,
                                               filtered_ ? y_filter_.phi() : Eigen::Matrix3d::Zero(),
                                               filtered_ ? y_filter_.gamma() : Eigen::Vector3d::UnitX());
    }
  }

  void set_noise_variances(double deflection_m2, double accel_m2ps4) override {
    compensation_.set_variances(deflection_m2, accel_m2ps4);
  }

  void filter(const RegressionSignals& signals, bool usable) override {
    Sample in{model_.regressor(signals), model_.output(signals), usable};
    if (compensate_) noise_line_.push(compensation_.sample(signals));
    if (filtered_) {
      for (int i = 0; i < N; ++i) {
        psi_filters_[static_cast<std::size_t>(i)].step(in.psi[i]);
        in.psi[i] = psi_filters_[static_cast<std::size_t>(i)].value();
      }
      y_filter_.step(in.y);
      in.y = y_filter_.value();
    }
    line_.push(in);
  }
  void update(double forgetting) override {
    const Sample& s = line_.oldest();
    error_ = algorithm_.update(s.psi, s.y, forgetting);
    if (compensate_) {
      compensation_.accumulate(noise_line_.oldest(), forgetting);
      compensate();
    }
  }
  bool usable() const override { return line_.oldest().usable; }
  PhysicalEstimate physical() const override { return model_.physical(estimate()); }
  double damper_force(double v) const override { return model_.damper_force(estimate(), v); }
  bool noise_compensated() const override { return compensated_; }
  double condition() const override { return algorithm_.condition(); }
  double min_information() const override {
    if constexpr (kSquareRoot) {
      return algorithm_.min_information_diagonal();
    } else {
      return 1.0 / algorithm_.covariance().diagonal().maxCoeff();
    }
  }
  double body_mass_std_kg(double error_variance) const override {
    if constexpr (requires { model_.spring_stiffness_npm; }) {
      // The body mass is the last parameter (times cB) in every (4.1) form.
      const double p = algorithm_.last_parameter_covariance();
      return std::sqrt(std::max(0.0, p * error_variance)) * model_.spring_stiffness_npm;
    } else {
      return 0.0;  // known in the diagnosis form
    }
  }
  double last_error() const override { return error_; }

  void save(EstimatorSnapshot& snapshot) const override {
    snapshot.set_parameter_count(N);
    snapshot.set_algorithm(kSquareRoot ? "DSFI" : "RLS");
    write_row_major(algorithm_.estimate(), *snapshot.mutable_theta());
    snapshot.clear_noise_matrix();
    snapshot.clear_noise_rhs();
    if (compensate_) {
      write_row_major(compensation_.information(), *snapshot.mutable_noise_matrix());
      write_row_major(compensation_.rhs(), *snapshot.mutable_noise_rhs());
    }
    if constexpr (kSquareRoot) {
      write_row_major(algorithm_.root_information(), *snapshot.mutable_matrix());
      write_row_major(algorithm_.rhs(), *snapshot.mutable_rhs());
    } else {
      write_row_major(algorithm_.covariance(), *snapshot.mutable_matrix());
      snapshot.clear_rhs();
    }
  }

  bool restore(const EstimatorSnapshot& snapshot, std::string& why) override {
    const char* algorithm = kSquareRoot ? "DSFI" : "RLS";
    if (snapshot.algorithm() != algorithm) {
      why = "snapshot is for " + snapshot.algorithm() + ", estimator is " + algorithm;
      return false;
    }
    if (snapshot.parameter_count() != N || snapshot.theta_size() != N || snapshot.matrix_size() != N * N ||
        (kSquareRoot && snapshot.rhs_size() != N)) {
      why = "snapshot has " + std::to_string(snapshot.theta_size()) + " parameters, estimator " + std::to_string(N);
      return false;
    }
    const auto m = read_row_major<typename Algorithm::Matrix>(snapshot.matrix());
    if (!m.allFinite()) {
      why = "snapshot matrix is not finite";
      return false;
    }
    // The noise moments belong with the information they were accumulated
    // beside; a snapshot without them (compensation off when saved) gives
    // none, and the compensation grows back with new data.
    typename Algorithm::Matrix noise_m = Algorithm::Matrix::Zero();
    typename Algorithm::Vector noise_v = Algorithm::Vector::Zero();
    if (compensate_ && snapshot.noise_matrix_size() == N * N && snapshot.noise_rhs_size() == N) {
      noise_m = read_row_major<typename Algorithm::Matrix>(snapshot.noise_matrix());
      noise_v = read_row_major<typename Algorithm::Vector>(snapshot.noise_rhs());
      if (!noise_m.allFinite() || !noise_v.allFinite()) {
        why = "snapshot noise moments are not finite";
        return false;
      }
    }
    if constexpr (kSquareRoot) {
      algorithm_.set_state(m, read_row_major<typename Algorithm::Vector>(snapshot.rhs()));
    } else {
      algorithm_.set_state(read_row_major<typename Algorithm::Vector>(snapshot.theta()), m);
    }
    compensation_.set_state(noise_m, noise_v);
    if (compensate_) compensate();
    return true;
  }

 private:
  using Vector = typename Algorithm::Vector;
  using Matrix = typename Algorithm::Matrix;
  struct Sample {
    Vector psi = Vector::Zero();
    double y = 0;
    bool usable = false;  // a line not yet filled holds nothing to learn
  };

  // A matrix (or vector) in a snapshot's repeated field, row after row
  // (reading: the caller checked the field's size).
  template <typename Dense, typename Field>
  static void write_row_major(const Dense& m, Field& field) {
    field.Clear();
    field.Reserve(static_cast<int>(m.size()));
    for (int r = 0; r < m.rows(); ++r) {
      for (int c = 0; c < m.cols(); ++c) field.Add(m(r, c));
    }
  }
  template <typename Dense, typename Field>
  static Dense read_row_major(const Field& field) {
    Dense m;
    for (int r = 0; r < m.rows(); ++r) {
      for (int c = 0; c < m.cols(); ++c) m(r, c) = field.Get(r * static_cast<int>(m.cols()) + c);
    }
    return m;
  }

  const Vector& estimate() const { return compensated_ ? compensated_estimate_ : algorithm_.estimate(); }

  void compensate() {
    compensated_ = compensation_.correct(
        algorithm_.estimate(), [&](const Vector& g) { return algorithm_.covariance_times(g); }, compensated_estimate_);
  }

  Model model_;
  Algorithm algorithm_;
  std::array<StateVariableFilter, N> psi_filters_{};
  StateVariableFilter y_filter_;
  bool filtered_ = false;
  DelayLine<Sample> line_;  // update() takes its oldest
  double error_ = 0;
  bool compensate_ = false;
  NoiseCompensation<Model> compensation_;
  DelayLine<typename NoiseCompensation<Model>::Moments> noise_line_;  // beside line_
  Vector compensated_estimate_ = Vector::Zero();
  bool compensated_ = false;  // the last correction held
};

}  // namespace suspension::estimation
