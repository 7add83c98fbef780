# The supervisor's logic, without DDS (docs/architecture.md rule 1).
add_library(suspension_supervisor_core supervisor_core.cpp accel_consistency.cpp manoeuvre_preview.cpp
  vehicle_parity.cpp)
target_include_directories(suspension_supervisor_core PUBLIC "${PROJECT_SOURCE_DIR}/services")
target_link_libraries(suspension_supervisor_core PUBLIC suspension::config suspension::estimation suspension::estimation_config
  suspension::vehicle_params
  suspension::control suspension::diagnosis suspension::interfaces)
suspension_warnings(suspension_supervisor_core)
add_library(suspension::supervisor_core ALIAS suspension_supervisor_core)
