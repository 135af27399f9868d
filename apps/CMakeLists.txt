# the rgbdlab binary: one thin file per subcommand
add_executable(rgbdlab
  main.cpp
  args.cpp
)
target_link_libraries(rgbdlab PRIVATE rgbdlab::core)
rgbdlab_target_defaults(rgbdlab)
