# Command line, configuration and shutdown shared by every process.
find_package(CLI11 REQUIRED)
add_library(suspension_node_support node_options.cpp lockstep_start.cpp realtime.cpp crash_report.cpp command_line.cpp)
target_include_directories(suspension_node_support PUBLIC "${PROJECT_SOURCE_DIR}/services")
target_link_libraries(suspension_node_support PUBLIC suspension::config suspension::log suspension::dds CLI11::CLI11)
# What --version says: the project's version and the commit built from
# (cmake/WriteRevision.cmake, run at every build).
set(revision_header "${CMAKE_CURRENT_BINARY_DIR}/generated/suspension_revision.h")
add_custom_target(suspension_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${revision_header}
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteRevision.cmake
  BYPRODUCTS ${revision_header}
  COMMENT "Revision for --version"
  VERBATIM)
add_dependencies(suspension_node_support suspension_revision)
target_include_directories(suspension_node_support PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
set_source_files_properties(command_line.cpp PROPERTIES COMPILE_DEFINITIONS
  "SUSPENSION_VERSION=\"${PROJECT_VERSION}\""
  # GCC 12 at -O2 sees a null std::string inside CLI11's detail::split,
  # inlined from the header (a false positive: the vector's own storage).
  COMPILE_OPTIONS "-Wno-null-dereference")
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
