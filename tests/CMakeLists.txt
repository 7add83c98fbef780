add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(cli)
add_subdirectory(system)
