add_library(jointly_evolve src/ga.cpp src/nlopt_optimizer.cpp src/problem.cpp)
target_include_directories(jointly_evolve PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The top level's find_package(NLopt) may pick either of Debian's two configurations: the C
# library (NLopt::nlopt) or the one built with the C++ algorithms (NLopt::nlopt_cxx). Both carry
# the C API that nlopt.hpp wraps; link exactly one.
if(TARGET NLopt::nlopt)
  set(jointly_nlopt NLopt::nlopt)
else()
  set(jointly_nlopt NLopt::nlopt_cxx)
endif()
target_link_libraries(jointly_evolve PUBLIC jointly_fitness TBB::tbb PRIVATE ${jointly_nlopt})
