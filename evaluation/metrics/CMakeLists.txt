# evaluation metrics: ATE, RPE (TUM benchmark semantics)
rgbdlab_add_library(evaluation_metrics
  SOURCES
    error_stats.cpp
    script_stamps.cpp
    ate.cpp
    rpe.cpp
  DEPS rgbdlab::core)
