#include <jointly/robots/shape_json.hpp>

#include <jointly/core/error.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace jointly {
namespace {

std::optional<ShapeKind> kind_named(const std::string& name) {
  for (ShapeKind k : {ShapeKind::sphere, ShapeKind::capsule, ShapeKind::box, ShapeKind::half_space})
    if (shape_kind_name(k) == name) return k;
  return std::nullopt;
}

// The keys each kind takes, besides "kind" (and "link" for a body's shape).
std::vector<std::string_view> keys_of(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::sphere: return {"centre", "radius"};
    case ShapeKind::capsule: return {"a", "b", "radius"};
    case ShapeKind::box: return {"centre", "size", "rpy"};
    case ShapeKind::half_space: return {"point", "normal"};
  }
  return {};
}

void check_keys(const Json& json, const std::string& where, ShapeKind kind, ShapeUse use) {
  const std::vector<std::string_view> allowed = keys_of(kind);
  for (const auto& [key, value] : json.items()) {
    const bool known = key == "kind" || (key == "link" && use == ShapeUse::body) ||
                       std::find(allowed.begin(), allowed.end(), key) != allowed.end();
    if (!known) throw InputError(key_path(where, key) + ": unknown key for a " + std::string(shape_kind_name(kind)));
  }
}

Vec3 point(const Json& json, std::string_view key, const std::string& where) {
  return vec3(required(json, key, where), key_path(where, key));
}

double size(const Json& value, const std::string& where) { return number_within(value, where, 0, kMaxLength); }

Mat3 rpy_rotation(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

Shape read_box(const Json& json, const std::string& where) {
  const std::string at = key_path(where, "size");
  const Json& sizes = array(required(json, "size", where), at, "sizes");
  if (sizes.size() != 3) throw InputError(at + ": expected [sx, sy, sz], got " + shown(sizes));
  Vec3 half;
  for (int k = 0; k < 3; ++k) half[k] = size(sizes[k], key_path(at, "[" + std::to_string(k) + "]")) / 2;
  Vec3 rpy = Vec3::Zero();
  if (json.contains("rpy")) {
    const std::string r = key_path(where, "rpy");
    const Json& angles = array(json["rpy"], r, "angles");
    if (angles.size() != 3) throw InputError(r + ": expected [roll, pitch, yaw], got " + shown(angles));
    for (int k = 0; k < 3; ++k)
      rpy[k] = number_within(angles[k], key_path(r, "[" + std::to_string(k) + "]"), -2 * std::numbers::pi, 2 * std::numbers::pi);
  }
  return box(point(json, "centre", where), rpy_rotation(rpy), half);
}

Shape read_half_space(const Json& json, const std::string& where) {
  const Vec3 normal = point(json, "normal", where);
  if (!(std::abs(normal.norm() - 1) <= kUnitTolerance))
    throw InputError(key_path(where, "normal") + ": must be a unit vector, got " + shown(json["normal"]));
  return half_space(point(json, "point", where), normal.normalized());
}

}  // namespace

Shape read_shape(const Json& json, const std::string& where, ShapeUse use) {
  if (!json.is_object()) throw InputError(where + ": expected a shape {\"kind\": ...}, got " + shown(json));
  const std::string name = text(required(json, "kind", where), key_path(where, "kind"));
  const auto kind = kind_named(name);
  if (name == "mesh")  // what a URDF's mesh-only link has: jointly measures primitive shapes only
    throw InputError(key_path(where, "kind") + ": 'mesh' is not a shape jointly measures; give the link capsules, spheres or boxes");
  if (!kind || (*kind == ShapeKind::half_space && use == ShapeUse::body))
    throw InputError(key_path(where, "kind") + ": unknown shape kind '" + name + "' (sphere, capsule, box" +
                     (use == ShapeUse::obstacle ? ", half_space)" : ")"));
  check_keys(json, where, *kind, use);
  switch (*kind) {
    case ShapeKind::sphere:
      return sphere(point(json, "centre", where), size(required(json, "radius", where), key_path(where, "radius")));
    case ShapeKind::capsule:
      return capsule(point(json, "a", where), point(json, "b", where),
                     size(required(json, "radius", where), key_path(where, "radius")));
    case ShapeKind::box: return read_box(json, where);
    case ShapeKind::half_space: return read_half_space(json, where);
  }
  return {};
}

Json shape_json(const Shape& s) {
  auto xyz = [](const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); };
  Json j = {{"kind", shape_kind_name(s.kind)}};
  switch (s.kind) {
    case ShapeKind::sphere:
      j["centre"] = xyz(s.a);
      j["radius"] = s.radius;
      break;
    case ShapeKind::capsule:
      j["a"] = xyz(s.a);
      j["b"] = xyz(s.b);
      j["radius"] = s.radius;
      break;
    case ShapeKind::box: {
      j["centre"] = xyz(s.a);
      j["size"] = xyz(2 * s.half_size);
      const Vec3 ypr = s.axes.eulerAngles(2, 1, 0);
      j["rpy"] = xyz(Vec3(ypr[2], ypr[1], ypr[0]));
      break;
    }
    case ShapeKind::half_space:
      j["point"] = xyz(s.a);
      j["normal"] = xyz(s.normal);
      break;
  }
  return j;
}

std::vector<Shape> read_obstacles(const Json& json, const std::string& where) {
  const Json& list = array(json, where, "obstacles");
  if (list.size() > kMaxObstacles)
    throw InputError(where + ": at most " + std::to_string(kMaxObstacles) + " obstacles, got " + std::to_string(list.size()));
  std::vector<Shape> obstacles;
  for (std::size_t k = 0; k < list.size(); ++k)
    obstacles.push_back(read_shape(list[k], key_path(where, "[" + std::to_string(k) + "]"), ShapeUse::obstacle));
  return obstacles;
}

Json obstacles_json(const std::vector<Shape>& obstacles) {
  Json list = Json::array();
  for (const Shape& s : obstacles) list.push_back(shape_json(s));
  return list;
}

Json world_shapes_json(const Model& model, const CollisionModel& collision, const Data& data) {
  Json shapes = Json::array();
  for (const BodyShape& s : collision.shapes) {
    Json shape = shape_json(transformed(world_frame(model, data, s.body), s.shape));
    shape["link"] = s.link;
    shapes.push_back(shape);
  }
  return shapes;
}

}  // namespace jointly
