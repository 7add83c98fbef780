add_subdirectory(corner)
add_subdirectory(supervisor)
