# The vehicle simulator: a library (tests and benchmarks use it) and the
# suspension-sim command.
add_library(suspension_sim
  plant_builder.cpp fault_injector.cpp fault_ledger.cpp diagnosis_score.cpp in_process_link.cpp simulation.cpp
  run_report.cpp conflict.cpp report_json.cpp)
target_include_directories(suspension_sim PUBLIC "${PROJECT_SOURCE_DIR}/tools")
target_link_libraries(suspension_sim PUBLIC
  suspension::dynamics suspension::vehicle_params suspension::config suspension::corner_core suspension::corner_snapshot suspension::supervisor_core
  Threads::Threads PRIVATE suspension::files nlohmann_json::nlohmann_json)
suspension_warnings(suspension_sim)
add_library(suspension::sim ALIAS suspension_sim)

add_executable(suspension-sim main.cpp)
target_link_libraries(suspension-sim PRIVATE suspension::sim suspension_sim_dds suspension_sim_recording suspension::log
                      suspension::files)
suspension_warnings(suspension-sim)
install(TARGETS suspension-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The DDS mode: the simulator as the vehicle only, the services as processes.
add_library(suspension_sim_dds dds_link.cpp)
target_link_libraries(suspension_sim_dds PUBLIC suspension::sim suspension::dds suspension::messages suspension::node_support)
suspension_warnings(suspension_sim_dds)

# suspension-sim --record: the in-process services' bus into an MCAP file.
add_library(suspension_sim_recording recording_tap.cpp)
target_link_libraries(suspension_sim_recording PUBLIC suspension::sim suspension::recording suspension::messages)
suspension_warnings(suspension_sim_recording)
