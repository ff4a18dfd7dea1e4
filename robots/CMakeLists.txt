# The built-in HRP-2 files are compiled in, so that the binaries need no data directory.
set(JOINTLY_HRP2_URDF ${CMAKE_CURRENT_SOURCE_DIR}/hrp2/hrp2.urdf)
set(JOINTLY_HRP2_PROFILE ${CMAKE_CURRENT_SOURCE_DIR}/hrp2/hrp2.profile.json)
set(builtin_cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_hrp2.cpp)
add_custom_command(
  OUTPUT ${builtin_cpp}
  COMMAND ${CMAKE_COMMAND} -DURDF=${JOINTLY_HRP2_URDF} -DPROFILE=${JOINTLY_HRP2_PROFILE} -DOUT=${builtin_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_builtin.cmake
  DEPENDS ${JOINTLY_HRP2_URDF} ${JOINTLY_HRP2_PROFILE} ${CMAKE_CURRENT_SOURCE_DIR}/embed_builtin.cmake
  VERBATIM)

add_library(jointly_robots src/json_input.cpp src/robot.cpp src/urdf.cpp ${builtin_cpp})
target_include_directories(jointly_robots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jointly_robots PUBLIC jointly_core nlohmann_json::nlohmann_json PkgConfig::URDFDOM)
