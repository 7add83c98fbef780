# Fault diagnosis (section 6): signal checks, parity equation and its
# evaluation, parameter signatures, fault states. No DDS.
add_library(suspension_diagnosis fault_state.cpp fault_report.cpp fault_memory.cpp fault_memory_file.cpp
  corner_diagnosis.cpp)
target_include_directories(suspension_diagnosis PUBLIC "${PROJECT_SOURCE_DIR}/common")
target_link_libraries(suspension_diagnosis PUBLIC Eigen3::Eigen suspension::proto suspension::estimation
  PRIVATE suspension::files)
suspension_warnings(suspension_diagnosis)
add_library(suspension::diagnosis ALIAS suspension_diagnosis)
