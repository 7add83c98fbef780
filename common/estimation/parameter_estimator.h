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

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace suspension::estimation {

// What an estimator has learned, to survive a restart: its normalised
// parameters and its information (DSFI: S and b = S theta, S row-major;
// RLS: P), and the errors-in-variables noise moments Q and q (empty when
// the compensation was off).
struct ParameterEstimatorState {
  std::string algorithm;  // "DSFI" or "RLS"
  std::uint32_t parameter_count = 0;
  std::vector<double> theta, matrix, rhs;
  std::vector<double> noise_matrix, noise_rhs;

  bool operator==(const ParameterEstimatorState&) const = default;
};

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
  virtual ParameterEstimatorState save() const = 0;
  // Takes a saved state of the same algorithm and size; false with the
  // reason, and nothing changed, otherwise.
  virtual bool restore(const ParameterEstimatorState& state, std::string& why) = 0;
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

  ParameterEstimatorState save() const override {
    ParameterEstimatorState state;
    state.parameter_count = N;
    state.algorithm = kSquareRoot ? "DSFI" : "RLS";
    write_row_major(algorithm_.estimate(), state.theta);
    if (compensate_) {
      write_row_major(compensation_.information(), state.noise_matrix);
      write_row_major(compensation_.rhs(), state.noise_rhs);
    }
    if constexpr (kSquareRoot) {
      write_row_major(algorithm_.root_information(), state.matrix);
      write_row_major(algorithm_.rhs(), state.rhs);
    } else {
      write_row_major(algorithm_.covariance(), state.matrix);
    }
    return state;
  }

  bool restore(const ParameterEstimatorState& state, std::string& why) override {
    const char* algorithm = kSquareRoot ? "DSFI" : "RLS";
    if (state.algorithm != algorithm) {
      why = "snapshot is for " + state.algorithm + ", estimator is " + algorithm;
      return false;
    }
    constexpr auto n = static_cast<std::size_t>(N);
    if (state.parameter_count != n || state.theta.size() != n || state.matrix.size() != n * n ||
        (kSquareRoot && state.rhs.size() != n)) {
      why = "snapshot has " + std::to_string(state.theta.size()) + " parameters, estimator " + std::to_string(N);
      return false;
    }
    const auto m = read_row_major<typename Algorithm::Matrix>(state.matrix);
    if (!m.allFinite()) {
      why = "snapshot matrix is not finite";
      return false;
    }
    // The noise moments belong with the information they were accumulated
    // beside; a snapshot without them (compensation off when saved) gives
    // none, and the compensation grows back with new data.
    typename Algorithm::Matrix noise_m = Algorithm::Matrix::Zero();
    typename Algorithm::Vector noise_v = Algorithm::Vector::Zero();
    if (compensate_ && state.noise_matrix.size() == n * n && state.noise_rhs.size() == n) {
      noise_m = read_row_major<typename Algorithm::Matrix>(state.noise_matrix);
      noise_v = read_row_major<typename Algorithm::Vector>(state.noise_rhs);
      if (!noise_m.allFinite() || !noise_v.allFinite()) {
        why = "snapshot noise moments are not finite";
        return false;
      }
    }
    if constexpr (kSquareRoot) {
      algorithm_.set_state(m, read_row_major<typename Algorithm::Vector>(state.rhs));
    } else {
      algorithm_.set_state(read_row_major<typename Algorithm::Vector>(state.theta), m);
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

  // A matrix (or vector) as a state's values, row after row (reading: the
  // caller checked the size).
  template <typename Dense>
  static void write_row_major(const Dense& m, std::vector<double>& values) {
    values.clear();
    values.reserve(static_cast<std::size_t>(m.size()));
    for (int r = 0; r < m.rows(); ++r) {
      for (int c = 0; c < m.cols(); ++c) values.push_back(m(r, c));
    }
  }
  template <typename Dense>
  static Dense read_row_major(const std::vector<double>& values) {
    Dense m;
    for (int r = 0; r < m.rows(); ++r) {
      for (int c = 0; c < m.cols(); ++c) m(r, c) = values[static_cast<std::size_t>(r * m.cols() + c)];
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
