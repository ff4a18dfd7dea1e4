cmake_minimum_required(VERSION 3.22)
project(jointly VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Link-time optimisation in Release: the cycle's small functions (move_joint, the sweeps, the leg's
# closure) live in different files and are worth inlining across them.
include(CheckIPOSupported)
check_ipo_supported(RESULT ipo_supported OUTPUT ipo_message)
if(ipo_supported AND CMAKE_BUILD_TYPE STREQUAL "Release")
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  # The installed static libraries must also link into projects built without LTO: keep machine
  # code beside GCC's intermediate language in every object.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-ffat-lto-objects)
  endif()
endif()

option(JOINTLY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(JOINTLY_BENCHMARKS "Build the Google Benchmark programs" ON)
# The libFuzzer targets of tests/fuzz (clang only; scripts/fuzz configures them). Everything is
# built with the sanitizers and coverage instrumentation, so the fuzzer sees into the parsers.
option(JOINTLY_FUZZ "Build the libFuzzer targets (needs CMAKE_CXX_COMPILER=clang++)" OFF)
if(JOINTLY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "JOINTLY_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(JOINTLY_SANITIZE ON)
endif()
if(JOINTLY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Under AddressSanitizer Eigen stops trusting malloc's 16-byte alignment and frees through its
  # own aligned scheme, while the system's libpagmo (built without it) allocates with plain
  # malloc: a pagmo CMA-ES vector freed in our code read 8 bytes before its block. ASan's malloc
  # aligns to 16 bytes as glibc's does, so the sanitized build keeps Eigen's usual assumption.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 at -O2 and above warns of an overlapping memcpy inside libstdc++'s own std::string code,
# where none can happen (GCC bugs 105329 and 105651, fixed in 13): noise that would hide a real one.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(NLopt REQUIRED)
# find_package(NLopt) may pick either of Debian's two configurations: the C library (NLopt::nlopt)
# or the one built with the C++ algorithms (NLopt::nlopt_cxx). Both carry the C API that nlopt.hpp
# wraps; the libraries that use NLopt link exactly one.
if(TARGET NLopt::nlopt)
  set(jointly_nlopt NLopt::nlopt)
else()
  set(jointly_nlopt NLopt::nlopt_cxx)
endif()
# pagmo2's algorithms (evolve/src/pagmo_optimizer.cpp, the only file that includes its headers).
find_package(Pagmo REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
# Open MPI for evolution across machines (`jointly evolve --islands`): built wherever MPI is found,
# unless JOINTLY_MPI=OFF; without it every run is one island.
set(JOINTLY_MPI AUTO CACHE STRING "Build the island model on MPI: AUTO (where found), ON or OFF")
set(jointly_with_mpi OFF)
if(NOT JOINTLY_MPI STREQUAL "OFF")
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(jointly_with_mpi ON)
  elseif(JOINTLY_MPI STREQUAL "ON")
    message(FATAL_ERROR "JOINTLY_MPI=ON but MPI was not found (scripts/setup installs libopenmpi-dev)")
  endif()
endif()

include(cmake/Embed.cmake)
include(cmake/Package.cmake)
add_subdirectory(core)
add_subdirectory(robots)
add_subdirectory(fitness)
add_subdirectory(evolve)
add_subdirectory(runs)
jointly_install_package()

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  find_package(orocos_kdl REQUIRED)
  add_subdirectory(tests)
endif()
if(JOINTLY_BENCHMARKS)
  find_package(benchmark REQUIRED)
  find_package(orocos_kdl REQUIRED)
  add_subdirectory(tests/bench)
endif()
if(JOINTLY_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
