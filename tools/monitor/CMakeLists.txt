# suspension-monitor: what an engineer runs to watch a vehicle's faults.
add_executable(suspension-monitor main.cpp)
target_link_libraries(suspension-monitor PRIVATE suspension::diagnosis suspension::dds suspension::node_support suspension::log
                      nlohmann_json::nlohmann_json)
suspension_warnings(suspension-monitor)
install(TARGETS suspension-monitor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
