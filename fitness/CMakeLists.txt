add_library(jointly_fitness src/fitness.cpp src/metrics.cpp src/reachability.cpp src/sampler.cpp src/scenario.cpp src/task_file.cpp)
jointly_public_library(jointly_fitness fitness ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jointly_fitness PUBLIC jointly_robots PRIVATE ${jointly_nlopt})
