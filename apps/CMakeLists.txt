# the rgbdlab binary: one thin file per subcommand
add_executable(rgbdlab
  main.cpp
  args.cpp
  ate.cpp
  rpe.cpp
)
target_link_libraries(rgbdlab PRIVATE rgbdlab::core rgbdlab::evaluation_metrics)
rgbdlab_target_defaults(rgbdlab)
