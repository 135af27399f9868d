# evaluation metrics: ATE, RPE (TUM benchmark semantics), map scores (core/geometry's Embree
# closest point and k-d tree),
# overlap of consecutive truth frames, person detection scores
rgbdlab_add_library(evaluation_metrics
  SOURCES
    error_stats.cpp
    script_stamps.cpp
    ate.cpp
    rpe.cpp
    metrics_json.cpp
    map_score.cpp
    overlap.cpp
    detection.cpp
  DEPS rgbdlab::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS rgbdlab::geometry embree TBB::tbb)
