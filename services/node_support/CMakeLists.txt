# Command line, configuration and shutdown shared by every process.
add_library(suspension_node_support node_options.cpp lockstep_start.cpp realtime.cpp)
target_include_directories(suspension_node_support PUBLIC "${PROJECT_SOURCE_DIR}/services")
target_link_libraries(suspension_node_support PUBLIC suspension::config suspension::log suspension::dds)
suspension_warnings(suspension_node_support)
add_library(suspension::node_support ALIAS suspension_node_support)
