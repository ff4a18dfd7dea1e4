# One GoogleTest program; every *_test.cpp here is part of it.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(jointly_tests ${test_sources} support/kdl_tree.cpp)
target_include_directories(jointly_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jointly_tests PRIVATE jointly_runs orocos-kdl GTest::gtest_main)
# FCL is the collision oracle, for the tests only (as KDL is the kinematics one). Its pkg-config
# file asks for -std=c++11, so only its include directories and libraries are taken.
pkg_check_modules(FCL REQUIRED fcl)
target_include_directories(jointly_tests SYSTEM PRIVATE ${FCL_INCLUDE_DIRS})
target_link_libraries(jointly_tests PRIVATE ${FCL_LINK_LIBRARIES})
target_compile_definitions(jointly_tests PRIVATE
  JOINTLY_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
  JOINTLY_CLI="$<TARGET_FILE:jointly>"
  JOINTLY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  JOINTLY_CONFIGS="${CMAKE_SOURCE_DIR}/runs/configs")
add_dependencies(jointly_tests jointly)
include(GoogleTest)
gtest_discover_tests(jointly_tests DISCOVERY_TIMEOUT 60)
# The test programs link the libraries' machine code without link-time optimisation (the objects
# carry both): LTO speeds up the cycle the benchmarks measure, and only lengthens the test links.
set_target_properties(jointly_tests PROPERTIES INTERPROCEDURAL_OPTIMIZATION OFF)
# The test files compile in batches of 8 (a unity build) in every build: most of a test file's
# compile time is parsing GoogleTest, Eigen and nlohmann_json again, and the test program was the
# larger part of a fresh build. Names in a file's anonymous namespace must differ from the other
# test files' for it.
set_target_properties(jointly_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)

# `jointly view`'s page in headless Chromium (tests/browser/viewer_test.mjs); it skips (exit 77)
# without Chromium or the three.js cache, and is skipped here without node: scripts/setup installs
# all three.
find_program(JOINTLY_NODE node)
if(JOINTLY_NODE)
  add_test(NAME viewer_in_chromium COMMAND ${JOINTLY_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer_test.mjs $<TARGET_FILE:jointly>)
else()
  add_test(NAME viewer_in_chromium COMMAND sh -c "echo 'skipped: node not found (scripts/setup installs it)'; exit 77")
endif()
set_tests_properties(viewer_in_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# The control cycle's heap allocations, counted by a malloc of the test's own: a program apart,
# so that nothing else runs on that allocator (tests/allocations/cycle_allocations_test.cpp).
add_executable(jointly_allocation_tests allocations/cycle_allocations_test.cpp)
target_link_libraries(jointly_allocation_tests PRIVATE jointly_robots jointly_fitness GTest::gtest_main)
set_target_properties(jointly_allocation_tests PROPERTIES INTERPROCEDURAL_OPTIMIZATION OFF)
gtest_discover_tests(jointly_allocation_tests DISCOVERY_TIMEOUT 60)

# The island model on two MPI ranks of this machine (tests/mpi/): mpirun oversubscribes the two
# cores, and may run as root where CI does. Without MPI the entry says it is skipped.
if(jointly_with_mpi)
  file(GLOB mpi_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
  add_executable(jointly_island_tests ${mpi_test_sources})
  target_link_libraries(jointly_island_tests PRIVATE jointly_runs GTest::gtest)
  set_target_properties(jointly_island_tests PROPERTIES INTERPROCEDURAL_OPTIMIZATION OFF)
  target_compile_definitions(jointly_island_tests PRIVATE JOINTLY_CONFIGS="${CMAKE_SOURCE_DIR}/runs/configs")
  find_program(JOINTLY_MPIRUN NAMES mpirun mpiexec REQUIRED)
  add_test(NAME islands_on_two_ranks COMMAND ${JOINTLY_MPIRUN} -n 2 --oversubscribe $<TARGET_FILE:jointly_island_tests>)
  add_test(NAME islands_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mpi/islands_cli.sh ${JOINTLY_MPIRUN}
    $<TARGET_FILE:jointly> ${CMAKE_CURRENT_SOURCE_DIR}/data/islands_smoke.json)
  # Paused after every generation of a run migrating after every one and of one migrating every 5.
  add_test(NAME islands_resume_sweep COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mpi/islands_resume_sweep.sh ${JOINTLY_MPIRUN}
    $<TARGET_FILE:jointly> ${CMAKE_CURRENT_SOURCE_DIR}/data/islands_every1.json ${CMAKE_CURRENT_SOURCE_DIR}/data/islands_every5.json)
  set_tests_properties(islands_on_two_ranks islands_cli islands_resume_sweep PROPERTIES TIMEOUT 300 RUN_SERIAL ON
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
else()
  foreach(name islands_on_two_ranks islands_cli islands_resume_sweep)
    add_test(NAME ${name} COMMAND sh -c "echo 'skipped: built without MPI (scripts/setup installs libopenmpi-dev)'; exit 77")
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
endif()
