# evaluation libraries
add_subdirectory(metrics)
add_subdirectory(sweep)
add_subdirectory(evaluate)
add_subdirectory(run)
add_subdirectory(render)
