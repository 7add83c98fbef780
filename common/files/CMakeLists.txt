# Checks on the paths a program reads and writes (regular files, bounded
# reads); header-only.
add_library(suspension_files INTERFACE)
target_include_directories(suspension_files INTERFACE "${PROJECT_SOURCE_DIR}/common")
add_library(suspension::files ALIAS suspension_files)
