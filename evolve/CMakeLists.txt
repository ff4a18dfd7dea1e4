add_library(jointly_evolve src/ga.cpp src/gain_problem.cpp src/nlopt_optimizer.cpp src/optimizer.cpp src/problem.cpp
  src/checkpoint.cpp)
jointly_public_library(jointly_evolve evolve ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jointly_evolve PUBLIC jointly_fitness TBB::tbb PRIVATE ${jointly_nlopt})
