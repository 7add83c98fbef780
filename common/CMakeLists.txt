add_subdirectory(log)
add_subdirectory(config)
add_subdirectory(dds)
add_subdirectory(dynamics)
