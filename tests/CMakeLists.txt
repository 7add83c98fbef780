add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(cli)
add_subdirectory(system)
add_subdirectory(docs)
# The fuzz targets' corpus, replayed (tests/fuzz; fuzzing itself: tools/fuzz).
if(NOT SUSPENSION_FUZZ)
  add_subdirectory(fuzz)
endif()
