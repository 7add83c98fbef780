# What a receiver accepts from the bus: which writer it follows and how far
# a stream's sequence and time may move. No DDS: the nodes feed it the
# wire's numbers; unit tests and the fuzz targets drive it directly.
add_library(suspension_bus INTERFACE)
target_include_directories(suspension_bus INTERFACE "${PROJECT_SOURCE_DIR}/common")
add_library(suspension::bus ALIAS suspension_bus)
