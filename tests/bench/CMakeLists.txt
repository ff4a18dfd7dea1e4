# Google Benchmark program: the agents' control cycle against KDL's whole-tree FK and COM.
add_executable(jointly_bench cycle_bench.cpp ${CMAKE_SOURCE_DIR}/tests/support/kdl_tree.cpp)
target_include_directories(jointly_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(jointly_bench PRIVATE jointly_robots orocos-kdl benchmark::benchmark)
# FCL beside the cycle's own distances (BM_FclDistance), as KDL beside its kinematics.
pkg_check_modules(FCL REQUIRED fcl)
target_include_directories(jointly_bench SYSTEM PRIVATE ${FCL_INCLUDE_DIRS})
target_link_libraries(jointly_bench PRIVATE ${FCL_LINK_LIBRARIES})

# Google Benchmark program: evaluation throughput, and our GA next to pagmo2's optimisers at equal
# budget (pagmo2 is a dependency of jointly::evolve).
add_executable(jointly_evolve_bench evolve_bench.cpp)
target_include_directories(jointly_evolve_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(jointly_evolve_bench PRIVATE jointly_evolve benchmark::benchmark)
target_compile_definitions(jointly_evolve_bench PRIVATE JOINTLY_CONFIGS="${CMAKE_SOURCE_DIR}/runs/configs")
target_link_libraries(jointly_evolve_bench PRIVATE Pagmo::pagmo)
target_compile_definitions(jointly_evolve_bench PRIVATE JOINTLY_HAVE_PAGMO)
