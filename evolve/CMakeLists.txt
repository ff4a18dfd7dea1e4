add_library(jointly_evolve src/checkpoint.cpp src/ga.cpp src/gain_problem.cpp src/island_network.cpp src/islands.cpp
  src/nlopt_optimizer.cpp src/optimizer.cpp src/pagmo_optimizer.cpp src/problem.cpp src/statistics.cpp)
jointly_public_library(jointly_evolve evolve ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jointly_evolve PUBLIC jointly_fitness TBB::tbb PRIVATE ${jointly_nlopt} Pagmo::pagmo)
if(jointly_with_mpi)
  target_link_libraries(jointly_evolve PRIVATE MPI::MPI_CXX)
  set_source_files_properties(src/island_network.cpp PROPERTIES COMPILE_DEFINITIONS JOINTLY_HAVE_MPI)
endif()
