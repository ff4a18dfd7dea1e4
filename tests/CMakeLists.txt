# One GoogleTest program; every *_test.cpp here is part of it.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(jointly_tests ${test_sources} support/kdl_tree.cpp)
target_include_directories(jointly_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jointly_tests PRIVATE jointly_runs orocos-kdl GTest::gtest_main)
target_compile_definitions(jointly_tests PRIVATE
  JOINTLY_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
  JOINTLY_CLI="$<TARGET_FILE:jointly>"
  JOINTLY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  JOINTLY_SCENARIOS="${CMAKE_SOURCE_DIR}/runs/configs/scenarios")
add_dependencies(jointly_tests jointly)
include(GoogleTest)
gtest_discover_tests(jointly_tests DISCOVERY_TIMEOUT 60)
