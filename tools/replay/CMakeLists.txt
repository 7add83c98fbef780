# suspension-replay: a recording back on the bus, or a corner re-run
# offline on it.
add_library(suspension_corner_rerun corner_rerun.cpp)
target_include_directories(suspension_corner_rerun PUBLIC "${PROJECT_SOURCE_DIR}/tools")
target_link_libraries(suspension_corner_rerun PUBLIC suspension::config PRIVATE suspension::corner_core
                      suspension::messages suspension::recording)
suspension_warnings(suspension_corner_rerun)

add_executable(suspension-replay main.cpp replay_publisher.cpp)
target_include_directories(suspension-replay PRIVATE "${PROJECT_SOURCE_DIR}/tools")
target_link_libraries(suspension-replay PRIVATE suspension_corner_rerun suspension::recording suspension::dds
                      suspension::node_support suspension::log nlohmann_json::nlohmann_json)
suspension_warnings(suspension-replay)
install(TARGETS suspension-replay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
