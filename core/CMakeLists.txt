add_library(jointly_core
  src/agents.cpp
  src/clearance.cpp
  src/collision.cpp
  src/controller.cpp
  src/episode.cpp
  src/hold.cpp
  src/model.cpp
  src/segment_boxes.cpp
  src/speed.cpp
  src/support.cpp
  src/task.cpp)
jointly_public_library(jointly_core core ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jointly_core PUBLIC Eigen3::Eigen)
