#include <jointly/fitness/task_file.hpp>

#include <jointly/core/error.hpp>

#include <numbers>

namespace jointly {
namespace {

std::vector<Vec3> points(const Json& value, const std::string& where) {
  const Json& list = array(value, where, "[x, y, z]");
  if (list.empty() || list.size() > kMaxTaskWaypoints)
    throw InputError(where + ": expected 1 to " + std::to_string(kMaxTaskWaypoints) + " points, got " + std::to_string(list.size()));
  std::vector<Vec3> result;
  for (std::size_t k = 0; k < list.size(); ++k) result.push_back(vec3(list[k], key_path(where, "[" + std::to_string(k) + "]")));
  return result;
}

double length(const Json& object, std::string_view key, const std::string& where) {
  return number_within(required(object, key, where), key_path(where, key), kMinTaskLength, kMaxLength);
}

// Refuses, before sampling, a curve that would give more than kMaxTaskWaypoints samples.
void check_samples(double curve_length, double spacing, const std::string& where) {
  if (!(curve_length / spacing <= static_cast<double>(kMaxTaskWaypoints - 1)))  // sample_count() = ceil(ratio) + 1
    throw InputError(key_path(where, "spacing") + ": " + number_text(spacing) + " m would sample more than " +
                     std::to_string(kMaxTaskWaypoints) + " waypoints");
}

std::vector<Vec3> circle(const Json& json, const std::string& where, double spacing, const std::string& curve_where) {
  require_object(json, where, {"centre", "normal", "radius"});
  const Vec3 centre = vec3(required(json, "centre", where), key_path(where, "centre"));
  const Vec3 normal = vec3(required(json, "normal", where), key_path(where, "normal"));
  if (!(normal.norm() >= kMinTaskLength))
    throw InputError(key_path(where, "normal") + ": must not be zero (at least " + number_text(kMinTaskLength) +
                     " long), got " + shown(json["normal"]));
  const double radius = length(json, "radius", where);
  check_samples(2 * std::numbers::pi * radius, spacing, curve_where);
  return sample_circle(centre, normal, radius, spacing);
}

std::vector<Vec3> curve(const Json& json, const std::string& where) {
  require_object(json, where, {"polyline", "circle", "spacing"});
  if (json.contains("polyline") == json.contains("circle"))
    throw InputError(where + ": expected one of polyline and circle, got " + shown(json));
  const double spacing = length(json, "spacing", where);
  if (json.contains("circle")) return circle(json["circle"], key_path(where, "circle"), spacing, where);
  const std::vector<Vec3> corners = points(json["polyline"], key_path(where, "polyline"));
  check_samples(polyline_length(corners), spacing, where);
  return sample_polyline(corners, spacing);
}

SpeedProfile::Shape speed_shape(const Json& value, const std::string& where) {
  const std::string name = text(value, where);
  if (const auto shape = speed_shape_named(name)) return *shape;
  throw InputError(where + ": unknown shape '" + name + "' (none, constant or minimum_jerk)");
}

SpeedProfile::Mode speed_mode(const Json& value, const std::string& where) {
  const std::string name = text(value, where);
  if (const auto mode = speed_mode_named(name)) return *mode;
  throw InputError(where + ": unknown mode '" + name + "' (central or distributed)");
}

// A key that only one shape takes: required with it, refused with the others.
bool keyed_to_shape(const Json& json, std::string_view key, bool shape_takes_it, const std::string& where) {
  if (shape_takes_it) {
    required(json, key, where);
    return true;
  }
  if (json.contains(key)) throw InputError(key_path(where, key) + ": not used by this shape, got " + shown(json[std::string(key)]));
  return false;
}

}  // namespace

SpeedProfile read_speed_profile(const Json& json, const std::string& where) {
  require_object(json, where, {"shape", "mode", "speed", "duration"});
  SpeedProfile p;
  p.shape = speed_shape(required(json, "shape", where), key_path(where, "shape"));
  if (json.contains("mode")) p.mode = speed_mode(json["mode"], key_path(where, "mode"));
  if (keyed_to_shape(json, "speed", p.shape == SpeedProfile::Shape::constant, where))
    p.speed = number_within(json["speed"], key_path(where, "speed"), kMinSpeed, kMaxSpeed);
  if (keyed_to_shape(json, "duration", p.shape == SpeedProfile::Shape::minimum_jerk, where))
    p.duration = number_within(json["duration"], key_path(where, "duration"), kMinDuration, kMaxDuration);
  return p;
}

Json speed_profile_json(const SpeedProfile& p) {
  Json j = {{"shape", speed_shape_name(p.shape)}, {"mode", speed_mode_name(p.mode)}};
  if (p.shape == SpeedProfile::Shape::constant) j["speed"] = p.speed;
  if (p.shape == SpeedProfile::Shape::minimum_jerk) j["duration"] = p.duration;
  return j;
}


Task read_task(const Json& json, const std::string& where) {
  require_object(json, where, {"waypoints", "curve", "switch_radius", "lead", "speed", "obstacles"});
  if (json.contains("waypoints") == json.contains("curve"))
    throw InputError(where + ": expected one of waypoints and curve, got " + shown(json));
  Task task;
  task.waypoints = json.contains("waypoints") ? points(json["waypoints"], key_path(where, "waypoints"))
                                              : curve(json["curve"], key_path(where, "curve"));
  if (json.contains("switch_radius")) task.switch_radius = length(json, "switch_radius", where);
  if (json.contains("lead")) task.lead = number_within(json["lead"], key_path(where, "lead"), 0, kMaxLead);
  if (json.contains("speed")) task.speed = read_speed_profile(json["speed"], key_path(where, "speed"));
  if (json.contains("obstacles")) task.obstacles = read_obstacles(json["obstacles"], key_path(where, "obstacles"));
  return task;
}

Task load_task(const std::string& path) { return read_task(read_json_file(path), path); }

Json task_json(const Task& task) {
  Json j = {{"waypoints", points_json(task.waypoints)}, {"switch_radius", task.switch_radius}, {"lead", task.lead},
            {"speed", speed_profile_json(task.speed)}};
  if (!task.obstacles.empty()) j["obstacles"] = obstacles_json(task.obstacles);
  return j;
}

}  // namespace jointly
