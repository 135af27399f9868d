# evaluation metrics: ATE, RPE (TUM benchmark semantics)
rgbdlab_add_library(evaluation_metrics
  SOURCES
    error_stats.cpp
    script_stamps.cpp
    ate.cpp
    rpe.cpp
    metrics_json.cpp
  DEPS rgbdlab::core nlohmann_json::nlohmann_json)
