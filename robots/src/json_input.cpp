#include <jointly/robots/json_input.hpp>

#include <jointly/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace jointly {

Json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the file");
  try {
    return Json::parse(in);
  } catch (const Json::parse_error& e) {
    throw InputError(path + ": not valid JSON (" + e.what() + ")");
  }
}

std::string key_path(const std::string& where, std::string_view key) {
  // "file.json: a.b[2].c": the file, then the path of keys inside it.
  if (where.find(": ") == std::string::npos) return where + ": " + std::string(key);
  if (!key.empty() && key.front() == '[') return where + std::string(key);
  return where + "." + std::string(key);
}

void require_object(const Json& object, const std::string& where, std::initializer_list<std::string_view> allowed) {
  if (!object.is_object()) throw InputError(where + ": expected an object, got " + object.dump());
  for (const auto& [key, value] : object.items())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw InputError(key_path(where, key) + ": unknown key");
}

const Json& required(const Json& object, std::string_view key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(key_path(where, key) + ": missing");
  return *it;
}

double finite_number(const Json& value, const std::string& where) {
  if (!value.is_number()) throw InputError(where + ": expected a number, got " + value.dump());
  const double v = value.get<double>();
  if (!std::isfinite(v)) throw InputError(where + ": not a finite number");
  return v;
}

std::string text(const Json& value, const std::string& where) {
  if (!value.is_string()) throw InputError(where + ": expected a string, got " + value.dump());
  return value.get<std::string>();
}

Vec3 vec3(const Json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 3) throw InputError(where + ": expected [x, y, z], got " + value.dump());
  return {finite_number(value[0], where + "[0]"), finite_number(value[1], where + "[1]"),
          finite_number(value[2], where + "[2]")};
}

long integer_at_least(const Json& value, const std::string& where, long minimum) {
  if (!value.is_number_integer()) throw InputError(where + ": expected an integer, got " + value.dump());
  const long v = value.get<long>();
  if (v < minimum) throw InputError(where + ": must be at least " + std::to_string(minimum) + ", got " + value.dump());
  return v;
}

Vec2 interval(const Json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 2) throw InputError(where + ": expected [low, high], got " + value.dump());
  const Vec2 v{finite_number(value[0], where + "[0]"), finite_number(value[1], where + "[1]")};
  if (!(v[0] < v[1])) throw InputError(where + ": low must be below high, got " + value.dump());
  return v;
}

}  // namespace jointly
