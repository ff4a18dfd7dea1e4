# The held-out scenario that `jointly compare` uses by default is compiled in.
set(heldout_cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp)
jointly_embed(${heldout_cpp} builtin_heldout_scenario=${CMAKE_CURRENT_SOURCE_DIR}/configs/scenarios/hrp2_heldout.json)

add_library(jointly_runs src/cli_common.cpp src/compare_command.cpp src/evolution.cpp src/episode_file.cpp src/evolve_command.cpp src/output.cpp
  src/progress.cpp src/reach_command.cpp src/robot_command.cpp src/run_config.cpp ${heldout_cpp})
target_sources(jointly_runs PRIVATE src/certify_command.cpp src/sample_targets_command.cpp src/study_command.cpp
  src/tolerance_command.cpp)

# `jointly view`: the page template and script are compiled in; the pinned three.js is read at run
# time from the cache that scripts/setup fills (JOINTLY_THREE_DIR in the environment overrides it).
set(viewer_cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp)
jointly_embed(${viewer_cpp} viewer_page_template=${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html
                            viewer_script=${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/three-version JOINTLY_THREE_VERSION LIMIT_COUNT 1)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/three-version)
if(NOT "$ENV{XDG_CACHE_HOME}" STREQUAL "")
  set(user_cache $ENV{XDG_CACHE_HOME})
else()
  set(user_cache $ENV{HOME}/.cache)
endif()
set(JOINTLY_CACHE_DIR ${user_cache}/jointly CACHE PATH "where scripts/setup keeps three.js for jointly view")
target_sources(jointly_runs PRIVATE src/view_command.cpp ${viewer_cpp})
set_source_files_properties(src/view_command.cpp PROPERTIES COMPILE_DEFINITIONS
  "JOINTLY_THREE_VERSION=\"${JOINTLY_THREE_VERSION}\";JOINTLY_THREE_DIR=\"${JOINTLY_CACHE_DIR}/three-${JOINTLY_THREE_VERSION}\"")
target_include_directories(jointly_runs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jointly_runs PUBLIC jointly_evolve CLI11::CLI11)

add_executable(jointly src/main.cpp)
target_link_libraries(jointly PRIVATE jointly_runs)
target_compile_definitions(jointly PRIVATE JOINTLY_VERSION="${PROJECT_VERSION}")
