# What passes between the corner and the supervisor, and what each takes
# from and gives to the bus, as plain values: the one place both cores, the
# message conversions and the simulator's link include, so neither core
# includes the other's headers and the corner service links no supervisor
# code. No DDS, no logic beyond the two hand-over functions.
add_library(suspension_interfaces INTERFACE)
target_include_directories(suspension_interfaces INTERFACE "${PROJECT_SOURCE_DIR}/services")
target_link_libraries(suspension_interfaces INTERFACE suspension::diagnosis)
add_library(suspension::interfaces ALIAS suspension_interfaces)
