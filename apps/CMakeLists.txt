# the rgbdlab binary: one thin file per subcommand
add_executable(rgbdlab
  main.cpp
  args.cpp
  simulate.cpp
  ate.cpp
  rpe.cpp
  slam.cpp
  evaluate.cpp
  run.cpp
  export.cpp
  record.cpp
)
target_link_libraries(rgbdlab PRIVATE
  rgbdlab::core rgbdlab::sim rgbdlab::evaluation_metrics rgbdlab::slam_pipeline rgbdlab::evaluation_evaluate rgbdlab::evaluation_run)
target_compile_definitions(rgbdlab PRIVATE RGBDLAB_VERSION="${PROJECT_VERSION}")
rgbdlab_target_defaults(rgbdlab)
# the sweep and report subcommands; report finds reports/make_report.py in this source tree
target_sources(rgbdlab PRIVATE sweep.cpp report.cpp render.cpp calibrate.cpp)
target_link_libraries(rgbdlab PRIVATE rgbdlab::evaluation_sweep rgbdlab::evaluation_render)
target_compile_definitions(rgbdlab PRIVATE RGBDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
