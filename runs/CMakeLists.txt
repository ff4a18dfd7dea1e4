# The held-out scenario that `jointly compare` uses by default is compiled in.
set(heldout_cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp)
jointly_embed(${heldout_cpp} builtin_heldout_scenario=${CMAKE_CURRENT_SOURCE_DIR}/configs/scenarios/hrp2_heldout.json)

add_library(jointly_runs src/cli_common.cpp src/compare_command.cpp src/evolve_command.cpp src/output.cpp
  src/progress.cpp src/reach_command.cpp src/robot_command.cpp src/run_config.cpp ${heldout_cpp})
target_sources(jointly_runs PRIVATE src/certify_command.cpp src/tolerance_command.cpp)
target_include_directories(jointly_runs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jointly_runs PUBLIC jointly_evolve CLI11::CLI11)

add_executable(jointly src/main.cpp)
target_link_libraries(jointly PRIVATE jointly_runs)
target_compile_definitions(jointly PRIVATE JOINTLY_VERSION="${PROJECT_VERSION}")
