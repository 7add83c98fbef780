suspension_unit_test(config_test
  SOURCES config_test.cpp
  LIBS suspension::config)
target_compile_definitions(config_test PRIVATE SUSPENSION_DEPLOY_DIR="${SUSPENSION_DEPLOY_DIR}")

suspension_unit_test(logging_test
  SOURCES logging_test.cpp
  LIBS suspension::log)

suspension_unit_test(qos_test
  SOURCES qos_test.cpp
  LIBS suspension::dds)

suspension_unit_test(dynamics_test
  SOURCES dynamics_test.cpp
  LIBS suspension::dynamics suspension::sim)
target_compile_definitions(dynamics_test PRIVATE SUSPENSION_DEPLOY_DIR="${SUSPENSION_DEPLOY_DIR}")

suspension_unit_test(sim_test
  SOURCES sim_test.cpp
  LIBS suspension::sim)
target_compile_definitions(sim_test PRIVATE SUSPENSION_DEPLOY_DIR="${SUSPENSION_DEPLOY_DIR}")

suspension_unit_test(diagnosis_score_test
  SOURCES diagnosis_score_test.cpp
  LIBS suspension::sim)

suspension_unit_test(estimation_test
  SOURCES estimation_test.cpp
  LIBS suspension::estimation suspension::estimation_config)

suspension_unit_test(stacked_tolerance_fit_test
  SOURCES stacked_tolerance_fit_test.cpp
  LIBS suspension::estimation)

suspension_unit_test(noise_compensation_test
  SOURCES noise_compensation_test.cpp
  LIBS suspension::estimation suspension::dynamics)

suspension_unit_test(control_test
  SOURCES control_test.cpp
  LIBS suspension::control suspension::control_config suspension::dynamics)

suspension_unit_test(diagnosis_test
  SOURCES diagnosis_test.cpp
  LIBS suspension::diagnosis)

suspension_unit_test(fault_memory_test
  SOURCES fault_memory_test.cpp
  LIBS suspension::diagnosis)

suspension_unit_test(supervisor_test
  SOURCES supervisor_test.cpp
  LIBS suspension::supervisor_core suspension::corner_core suspension::control suspension::config suspension::dynamics)
target_compile_definitions(supervisor_test PRIVATE SUSPENSION_DEPLOY_DIR="${SUSPENSION_DEPLOY_DIR}")

suspension_unit_test(profile_test
  SOURCES profile_test.cpp
  LIBS suspension::dds)

suspension_unit_test(realtime_test
  SOURCES realtime_test.cpp
  LIBS suspension::node_support)

suspension_unit_test(lockstep_start_test
  SOURCES lockstep_start_test.cpp
  LIBS suspension::node_support)

suspension_unit_test(messages_test
  SOURCES messages_test.cpp
  LIBS suspension::messages)

suspension_unit_test(vehicle_parity_test
  SOURCES vehicle_parity_test.cpp
  LIBS suspension::supervisor_core suspension::estimation)

suspension_unit_test(bus_test
  SOURCES bus_test.cpp
  LIBS suspension::bus)

suspension_unit_test(crash_report_test
  SOURCES crash_report_test.cpp
  LIBS suspension::node_support)

suspension_unit_test(corner_snapshot_test
  SOURCES corner_snapshot_test.cpp
  LIBS suspension::corner_snapshot)

suspension_unit_test(corner_core_test
  SOURCES corner_core_test.cpp
  LIBS suspension::corner_core suspension::config)
target_compile_definitions(corner_core_test PRIVATE SUSPENSION_DEPLOY_DIR="${SUSPENSION_DEPLOY_DIR}")

suspension_unit_test(mcap_test
  SOURCES mcap_test.cpp
  LIBS suspension::mcap suspension::recording)

# The DDS Security files (issue 23), on key material of tools/pki (openssl).
suspension_unit_test(security_files_test
  SOURCES security_files_test.cpp
  LIBS suspension::dds)
target_compile_definitions(security_files_test PRIVATE SUSPENSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
