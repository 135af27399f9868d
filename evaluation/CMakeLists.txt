# evaluation libraries
add_subdirectory(metrics)
