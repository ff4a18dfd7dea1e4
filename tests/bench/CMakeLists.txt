# Google Benchmark program: the agents' control cycle against KDL's whole-tree FK and COM.
add_executable(jointly_bench cycle_bench.cpp ${CMAKE_SOURCE_DIR}/tests/support/kdl_tree.cpp)
target_include_directories(jointly_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(jointly_bench PRIVATE jointly_robots orocos-kdl benchmark::benchmark)
