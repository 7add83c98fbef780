#pragma once
// One estimation equation (regressors.h) with one algorithm (DSFI or RLS),
// behind a small interface so the corner can choose both from
// configuration; the per-sample work is one virtual call on fixed-size
// types.

#include "estimation/dsfi.h"
#include "estimation/regressors.h"
#include "estimation/rls.h"

#include "suspension/estimator_snapshot.pb.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>
#include <string>

namespace suspension::estimation {

class ParameterEstimator {
 public:
  virtual ~ParameterEstimator() = default;
  virtual void update(const RegressionSignals& signals, double forgetting) = 0;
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

  ModelEstimator(const Model& model, double initial_covariance) : model_(model), algorithm_(1.0, initial_covariance) {}

  void update(const RegressionSignals& signals, double forgetting) override {
    error_ = algorithm_.update(model_.regressor(signals), model_.output(signals), forgetting);
  }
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
      const double p = algorithm_.covariance()(N - 1, N - 1);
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
  double error_ = 0;
};

}  // namespace suspension::estimation
