add_subdirectory(sim)
if(SUSPENSION_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
