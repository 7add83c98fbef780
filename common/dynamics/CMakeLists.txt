add_library(suspension_dynamics
  actuators.cpp current_map.cpp quarter_car.cpp full_car.cpp road.cpp drive_profile.cpp sensor.cpp)
target_include_directories(suspension_dynamics PUBLIC "${PROJECT_SOURCE_DIR}/common")
target_link_libraries(suspension_dynamics PUBLIC Eigen3::Eigen)
suspension_warnings(suspension_dynamics)
add_library(suspension::dynamics ALIAS suspension_dynamics)

# Configuration -> model parameters (needs the schema; the models do not).
add_library(suspension_vehicle_params vehicle_params.cpp)
target_link_libraries(suspension_vehicle_params PUBLIC suspension::dynamics suspension::config)
suspension_warnings(suspension_vehicle_params)
add_library(suspension::vehicle_params ALIAS suspension_vehicle_params)
