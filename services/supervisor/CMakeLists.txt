# The DDS node: converts messages, runs the core (docs/architecture.md rule 1).
add_library(suspension_supervisor_node node/supervisor_node.cpp)
target_include_directories(suspension_supervisor_node PUBLIC "${PROJECT_SOURCE_DIR}/services")
target_link_libraries(suspension_supervisor_node PUBLIC suspension::supervisor_core suspension::dds suspension::messages
  suspension::node_support suspension::fault_memory_store
  suspension::service_manager PRIVATE suspension::files)
suspension_warnings(suspension_supervisor_node)

add_executable(suspension-supervisor main.cpp)
target_link_libraries(suspension-supervisor PRIVATE suspension_supervisor_node suspension::log)
suspension_warnings(suspension-supervisor)
install(TARGETS suspension-supervisor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
