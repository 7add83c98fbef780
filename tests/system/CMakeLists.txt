# Closed-loop quality against the targets of the issues, in the simulator.
suspension_unit_test(estimation_quality_test
  LABEL system
  SOURCES estimation_quality_test.cpp
  LIBS suspension::sim suspension::estimation)
target_compile_definitions(estimation_quality_test PRIVATE SUSPENSION_DEPLOY_DIR="${SUSPENSION_DEPLOY_DIR}")

suspension_unit_test(control_quality_test
  LABEL system
  SOURCES control_quality_test.cpp
  LIBS suspension::sim
  TIMEOUT 3600)
target_compile_definitions(control_quality_test PRIVATE SUSPENSION_DEPLOY_DIR="${SUSPENSION_DEPLOY_DIR}")

suspension_unit_test(diagnosis_quality_test
  LABEL system
  SOURCES diagnosis_quality_test.cpp
  LIBS suspension::sim)
target_compile_definitions(diagnosis_quality_test PRIVATE SUSPENSION_DEPLOY_DIR="${SUSPENSION_DEPLOY_DIR}")
