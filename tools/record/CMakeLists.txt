# suspension-record: the bus of a running vehicle into an MCAP file.
add_executable(suspension-record main.cpp bus_recorder.cpp)
target_include_directories(suspension-record PRIVATE "${PROJECT_SOURCE_DIR}/tools")
target_link_libraries(suspension-record PRIVATE suspension::recording suspension::dds suspension::node_support
                      suspension::log)
suspension_warnings(suspension-record)
install(TARGETS suspension-record RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
