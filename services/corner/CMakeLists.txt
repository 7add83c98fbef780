

# The DDS node: converts messages, runs the core (docs/architecture.md rule 1).
add_library(suspension_corner_node node/corner_node.cpp)
target_include_directories(suspension_corner_node PUBLIC "${PROJECT_SOURCE_DIR}/services")
target_link_libraries(suspension_corner_node PUBLIC suspension::corner_core suspension::dds suspension::messages
  suspension::node_support suspension::fault_memory_store suspension::corner_snapshot
  suspension::service_manager)
suspension_warnings(suspension_corner_node)

add_executable(suspension-corner main.cpp)
target_link_libraries(suspension-corner PRIVATE suspension_corner_node suspension::log)
suspension_warnings(suspension-corner)
install(TARGETS suspension-corner RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
