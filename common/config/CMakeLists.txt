add_library(suspension_config
  config_error.cpp
  text_proto.cpp
  limits_check.cpp
  overrides.cpp
  vehicle_config.cpp
  scenario_config.cpp)
target_include_directories(suspension_config PUBLIC "${PROJECT_SOURCE_DIR}/common")
target_link_libraries(suspension_config PUBLIC suspension::proto PRIVATE suspension::files)
suspension_warnings(suspension_config)
add_library(suspension::config ALIAS suspension_config)
