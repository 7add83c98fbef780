# The corner service's logic, without DDS (docs/architecture.md rule 1): the
# simulator runs it in-process, the DDS node wraps it.
add_library(suspension_corner_core corner_core.cpp)
target_include_directories(suspension_corner_core PUBLIC "${PROJECT_SOURCE_DIR}/services")
target_link_libraries(suspension_corner_core PUBLIC suspension::config suspension::dynamics suspension::vehicle_params
  suspension::estimation suspension::estimation_config suspension::control suspension::control_config suspension::diagnosis suspension::interfaces)
suspension_warnings(suspension_corner_core)
add_library(suspension::corner_core ALIAS suspension_corner_core)
