# Suspension control (section 5): design models, Riccati, observer,
# feedback laws, realisation, adaptation. No DDS (docs/architecture.md rule 1).
add_library(suspension_control body_modes.cpp quarter_car_design.cpp suspension_observer.cpp corner_controller.cpp)
target_include_directories(suspension_control PUBLIC "${PROJECT_SOURCE_DIR}/common")
target_link_libraries(suspension_control PUBLIC Eigen3::Eigen suspension::estimation suspension::dynamics)
suspension_warnings(suspension_control)
add_library(suspension::control ALIAS suspension_control)

# Configuration -> the controller's parameters (needs the schema; the
# controllers do not).
add_library(suspension_control_config controller_config.cpp)
target_link_libraries(suspension_control_config PUBLIC suspension::control suspension::proto)
suspension_warnings(suspension_control_config)
add_library(suspension::control_config ALIAS suspension_control_config)
