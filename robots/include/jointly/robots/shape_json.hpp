// Collision shapes in JSON: a body's shape in a profile, an obstacle in a task or a scenario.
//
//   {"kind": "sphere", "centre": [x, y, z], "radius": m}
//   {"kind": "capsule", "a": [x, y, z], "b": [x, y, z], "radius": m}      the segment a-b swept by a sphere
//   {"kind": "box", "centre": [x, y, z], "size": [sx, sy, sz], "rpy": [roll, pitch, yaw]}   rpy optional
//   {"kind": "half_space", "point": [x, y, z], "normal": [x, y, z]}       obstacles only: the solid
//                                                                          below the plane, normal out
// A body's shape also names its "link" and is in that link's frame; an obstacle is in the world.
// Ranges: coordinates within +-1000 m (kMaxLength); radius and sizes 0 to 1000 m; rpy within
// +-2 pi; the normal of unit length (within 1e-6). Anything else is an InputError naming the key.
#pragma once

#include <jointly/core/clearance.hpp>
#include <jointly/core/collision.hpp>
#include <jointly/robots/json_input.hpp>

#include <string>
#include <vector>

namespace jointly {

constexpr double kUnitTolerance = 1e-6;

enum class ShapeUse { obstacle, body };

Shape read_shape(const Json& json, const std::string& where, ShapeUse use);
Json shape_json(const Shape& shape);

// A list of obstacles, [shape, ...] (at most kMaxObstacles).
constexpr std::size_t kMaxObstacles = 1000;
std::vector<Shape> read_obstacles(const Json& json, const std::string& where);
Json obstacles_json(const std::vector<Shape>& obstacles);

// Every shape of the robot in the world frame at the frames of `data`, each with its "link".
Json world_shapes_json(const Model& model, const CollisionModel& collision, const Data& data);

}  // namespace jointly
