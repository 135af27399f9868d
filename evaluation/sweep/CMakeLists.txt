# the sweep runner: sweep files, the local process backend, the SQLite results store
rgbdlab_add_library(evaluation_sweep
  SOURCES
    sweep_spec.cpp
    local_backend.cpp
    results_store.cpp
    sweep_runner.cpp
    sweep_lock.cpp
  DEPS rgbdlab::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS SQLite::SQLite3)
