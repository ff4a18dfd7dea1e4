add_library(jointly_runs src/cli_common.cpp src/output.cpp src/reach_command.cpp src/robot_command.cpp)
target_include_directories(jointly_runs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jointly_runs PUBLIC jointly_evolve CLI11::CLI11)

add_executable(jointly src/main.cpp)
target_link_libraries(jointly PRIVATE jointly_runs)
