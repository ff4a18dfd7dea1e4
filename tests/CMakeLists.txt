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
