# The built-in HRP-2 files are compiled in, so that the binaries need no data directory.
set(builtin_cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_hrp2.cpp)
jointly_embed(${builtin_cpp}
  builtin_hrp2_urdf=${CMAKE_CURRENT_SOURCE_DIR}/hrp2/hrp2.urdf
  builtin_hrp2_profile=${CMAKE_CURRENT_SOURCE_DIR}/hrp2/hrp2.profile.json)

add_library(jointly_robots src/gains_file.cpp src/json_input.cpp src/profile.cpp src/shape_json.cpp src/stance.cpp src/urdf.cpp ${builtin_cpp})
jointly_public_library(jointly_robots robots ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jointly_robots PUBLIC jointly_core nlohmann_json::nlohmann_json PkgConfig::URDFDOM)
