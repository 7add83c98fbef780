#pragma once
// One estimation equation (regressors.h) with one algorithm (DSFI or RLS),
// behind a small interface so the corner can choose both from
// configuration; the per-sample work is one virtual call on fixed-size
// types.

#include "estimation/dsfi.h"
#include "estimation/regressors.h"
#include "estimation/rls.h"
#include "estimation/state_variable_filter.h"

#include "suspension/estimator_snapshot.pb.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <type_traits>
#include <string>

namespace suspension::estimation {

class ParameterEstimator {
 public:
  virtual ~ParameterEstimator() = default;
  // Builds psi and y from the (fast-filtered) signals and passes each
  // through the regression filter; every sample, excited or not, so the
  // filters stay in step.
  virtual void filter(const RegressionSignals& signals) = 0;
  // One estimator update with the latest filtered psi and y.
  virtual void update(double forgetting) = 0;
  virtual PhysicalEstimate physical() const = 0;
  // Damper force of the estimated characteristic at deflection velocity v.
  virtual double damper_force(double v) const = 0;
  virtual double condition() const = 0;
  virtual double min_information() const = 0;
  // Standard deviation of the body mass estimate, kg, given the variance of
  // the equation error.
  virtual double body_mass_std_kg(double error_variance) const = 0;
  virtual double last_error() const = 0;
  virtual void save(EstimatorSnapshot& snapshot) const = 0;
  virtual bool restore(const EstimatorSnapshot& snapshot, std::string& why) = 0;
};

template <typename Model, bool kSquareRoot>
class ModelEstimator final : public ParameterEstimator {
 public:
  static constexpr int N = Model::kParams;
  using Algorithm = std::conditional_t<kSquareRoot, Dsfi<N>, Rls<N>>;

  // filter_cutoff_hz <= 0: no regression filter (psi, y used as given).
  ModelEstimator(const Model& model, double initial_covariance, double filter_cutoff_hz = 0.0, double dt_s = 0.001)
      : model_(model), algorithm_(1.0, initial_covariance) {
    if (filter_cutoff_hz > 0.0) {
      for (auto& f : psi_filters_) f = StateVariableFilter(filter_cutoff_hz, dt_s);
      y_filter_ = StateVariableFilter(filter_cutoff_hz, dt_s);
      filtered_ = true;
    }
  }

  void filter(const RegressionSignals& signals) override {
    const typename Algorithm::Vector psi = model_.regressor(signals);
    const double y = model_.output(signals);
    if (!filtered_) {
      psi_ = psi;
      y_ = y;
      return;
    }
    for (int i = 0; i < N; ++i) {
      psi_filters_[static_cast<std::size_t>(i)].step(psi[i]);
      psi_[i] = psi_filters_[static_cast<std::size_t>(i)].value();
    }
    y_filter_.step(y);
    y_ = y_filter_.value();
  }
  void update(double forgetting) override { error_ = algorithm_.update(psi_, y_, forgetting); }
  PhysicalEstimate physical() const override { return model_.physical(algorithm_.estimate()); }
  double damper_force(double v) const override { return model_.damper_force(algorithm_.estimate(), v); }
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
    snapshot.clear_theta();
    snapshot.clear_matrix();
    snapshot.clear_rhs();
    for (int i = 0; i < N; ++i) snapshot.add_theta(algorithm_.estimate()[i]);
    if constexpr (kSquareRoot) {
      for (int r = 0; r < N; ++r) {
        for (int c = 0; c < N; ++c) snapshot.add_matrix(algorithm_.root_information()(r, c));
      }
      for (int i = 0; i < N; ++i) snapshot.add_rhs(algorithm_.rhs()[i]);
    } else {
      for (int r = 0; r < N; ++r) {
        for (int c = 0; c < N; ++c) snapshot.add_matrix(algorithm_.covariance()(r, c));
      }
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
    typename Algorithm::Matrix m;
    typename Algorithm::Vector v;
    for (int r = 0; r < N; ++r) {
      for (int c = 0; c < N; ++c) m(r, c) = snapshot.matrix(r * N + c);
    }
    if (!m.allFinite()) {
      why = "snapshot matrix is not finite";
      return false;
    }
    if constexpr (kSquareRoot) {
      for (int i = 0; i < N; ++i) v[i] = snapshot.rhs(i);
      algorithm_.set_state(m, v);
    } else {
      for (int i = 0; i < N; ++i) v[i] = snapshot.theta(i);
      algorithm_.set_state(v, m);
    }
    return true;
  }

 private:
  Model model_;
  Algorithm algorithm_;
  std::array<StateVariableFilter, N> psi_filters_{};
  StateVariableFilter y_filter_;
  bool filtered_ = false;
  typename Algorithm::Vector psi_ = Algorithm::Vector::Zero();
  double y_ = 0;
  double error_ = 0;
};

}  // namespace suspension::estimation
