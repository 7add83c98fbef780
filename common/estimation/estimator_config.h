#pragma once
// The estimator's settings from the configuration schema: the one place
// where `EstimatorConfig` becomes the plain `EstimatorSettings` the
// algorithms take (estimator_settings.h).

#include "estimation/estimator_settings.h"

#include "suspension/vehicle_config.pb.h"

namespace suspension::estimation {

EstimatorSettings estimator_settings(const config::EstimatorConfig& config);

}  // namespace suspension::estimation
