add_library(suspension_dynamics
  actuators.cpp current_map.cpp quarter_car.cpp full_car.cpp road.cpp drive_profile.cpp sensor.cpp)
target_include_directories(suspension_dynamics PUBLIC "${PROJECT_SOURCE_DIR}/common")
target_link_libraries(suspension_dynamics PUBLIC Eigen3::Eigen)
suspension_warnings(suspension_dynamics)
add_library(suspension::dynamics ALIAS suspension_dynamics)
