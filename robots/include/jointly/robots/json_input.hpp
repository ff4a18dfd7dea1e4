// Reading user JSON with errors that name the file, the key and the value.
#pragma once

#include <jointly/core/frame.hpp>

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace jointly {

using Json = nlohmann::json;

// Parses a JSON file; a missing file or a syntax error is an InputError naming the file.
Json read_json_file(const std::string& path);

// Where a value sits, for messages: "profile.json: soles[1].x".
std::string key_path(const std::string& where, std::string_view key);

// Rejects keys of `object` that are not in `allowed`, and a value that is not an object.
void require_object(const Json& object, const std::string& where, std::initializer_list<std::string_view> allowed);
const Json& required(const Json& object, std::string_view key, const std::string& where);

double finite_number(const Json& value, const std::string& where);
std::string text(const Json& value, const std::string& where);
Vec3 vec3(const Json& value, const std::string& where);
Vec2 interval(const Json& value, const std::string& where);  // [low, high], low < high
long integer_at_least(const Json& value, const std::string& where, long minimum);

// object[key] into `field` when the key is there, as an integer of at least `minimum`.
template <class Integer>
void read_integer(const Json& object, std::string_view key, const std::string& where, long minimum, Integer& field) {
  const auto it = object.find(key);
  if (it != object.end()) field = static_cast<Integer>(integer_at_least(*it, key_path(where, key), minimum));
}

}  // namespace jointly
