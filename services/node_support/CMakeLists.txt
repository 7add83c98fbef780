# Command line, configuration and shutdown shared by every process.
add_library(suspension_node_support node_options.cpp lockstep_start.cpp realtime.cpp crash_report.cpp)
target_include_directories(suspension_node_support PUBLIC "${PROJECT_SOURCE_DIR}/services")
target_link_libraries(suspension_node_support PUBLIC suspension::config suspension::log suspension::dds)
suspension_warnings(suspension_node_support)
add_library(suspension::node_support ALIAS suspension_node_support)

# A service's fault memory on disk and its clear requests (corner and
# supervisor nodes).
add_library(suspension_fault_memory_store fault_memory_store.cpp)
target_link_libraries(suspension_fault_memory_store PUBLIC suspension_node_support suspension::messages
  suspension::diagnosis PRIVATE suspension::files)
suspension_warnings(suspension_fault_memory_store)
add_library(suspension::fault_memory_store ALIAS suspension_fault_memory_store)

# Readiness and the watchdog for systemd (a no-op without NOTIFY_SOCKET).
add_library(suspension_service_manager service_manager.cpp)
target_include_directories(suspension_service_manager PUBLIC "${PROJECT_SOURCE_DIR}/services")
target_link_libraries(suspension_service_manager PUBLIC spdlog::spdlog PRIVATE PkgConfig::SYSTEMD)
suspension_warnings(suspension_service_manager)
add_library(suspension::service_manager ALIAS suspension_service_manager)
