add_library(suspension_estimation state_variable_filter.cpp corner_estimator.cpp snapshot_file.cpp
  stacked_tolerance_fit.cpp
  vehicle_estimator.cpp)
target_include_directories(suspension_estimation PUBLIC "${PROJECT_SOURCE_DIR}/common")
target_link_libraries(suspension_estimation PUBLIC Eigen3::Eigen suspension::proto PRIVATE suspension::files)
suspension_warnings(suspension_estimation)
add_library(suspension::estimation ALIAS suspension_estimation)
