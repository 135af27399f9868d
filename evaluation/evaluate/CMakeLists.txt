# evaluate a result folder against a dataset folder: metrics.json (INTERFACE.md)
rgbdlab_add_library(evaluation_evaluate
  SOURCES
    csv_fields.cpp
    frames_csv.cpp
    loops_csv.cpp
    covariance_csv.cpp
    dynamic_csv.cpp
    evaluate.cpp
    evaluation_output.cpp
  DEPS rgbdlab::core rgbdlab::evaluation_metrics nlohmann_json::nlohmann_json
  PRIVATE_DEPS rgbdlab::geometry)
