# Two programs built against an installed jointly, as a user's own project would:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<jointly's install prefix>
cmake_minimum_required(VERSION 3.22)
project(jointly_examples LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(jointly 0.1 REQUIRED)

add_executable(reach_target reach_target.cpp)
target_link_libraries(reach_target PRIVATE jointly::robots)

add_executable(evaluate_gains evaluate_gains.cpp)
target_link_libraries(evaluate_gains PRIVATE jointly::fitness)
