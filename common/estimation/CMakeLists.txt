add_library(suspension_estimation state_variable_filter.cpp corner_estimator.cpp stacked_tolerance_fit.cpp
  vehicle_estimator.cpp)
target_include_directories(suspension_estimation PUBLIC "${PROJECT_SOURCE_DIR}/common")
target_link_libraries(suspension_estimation PUBLIC Eigen3::Eigen)
suspension_warnings(suspension_estimation)
add_library(suspension::estimation ALIAS suspension_estimation)

# Configuration -> the estimator's settings (needs the schema; the
# estimators do not).
add_library(suspension_estimation_config estimator_config.cpp)
target_link_libraries(suspension_estimation_config PUBLIC suspension::estimation suspension::proto)
suspension_warnings(suspension_estimation_config)
add_library(suspension::estimation_config ALIAS suspension_estimation_config)
