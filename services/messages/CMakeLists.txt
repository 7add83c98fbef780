# Topic types <-> the cores' plain values, shared by the nodes, the
# simulator's DDS mode and the monitor.
add_library(suspension_messages messages.cpp)
target_include_directories(suspension_messages PUBLIC "${PROJECT_SOURCE_DIR}/services")
target_link_libraries(suspension_messages PUBLIC suspension::dds_types suspension::interfaces suspension::diagnosis)
suspension_warnings(suspension_messages)
add_library(suspension::messages ALIAS suspension_messages)
