add_subdirectory(core)
if(RGBDLAB_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()
