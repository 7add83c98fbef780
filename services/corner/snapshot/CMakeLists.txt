# A corner's snapshot in a file: the only place where the core's plain
# snapshot structs meet the snapshot message.
add_library(suspension_corner_snapshot corner_snapshot_file.cpp)
target_link_libraries(suspension_corner_snapshot PUBLIC suspension::corner_core suspension::proto
  PRIVATE suspension::files)
suspension_warnings(suspension_corner_snapshot)
add_library(suspension::corner_snapshot ALIAS suspension_corner_snapshot)
