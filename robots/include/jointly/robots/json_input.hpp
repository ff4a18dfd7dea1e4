// Reading user input files, and JSON in them, with errors that name the file, the key and the
// value. Every input file goes through read_input_file(), every JSON value through the readers
// below, so that the limits hold for every input kind:
//   - a file is at most kMaxJsonBytes (JSON) or the caller's limit (URDF); a directory, an
//     unreadable file or a symlink loop is refused with the system's reason;
//   - JSON nests at most kMaxJsonDepth arrays and objects; a number beyond double range is refused;
//   - every number is finite and within the range its key documents; integers are read at full
//     width and range-checked, never narrowed.
#pragma once

#include <jointly/core/frame.hpp>

#include <cstddef>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace jointly {

using Json = nlohmann::json;

constexpr std::size_t kMaxJsonBytes = std::size_t{64} << 20;  // 64 MiB
constexpr int kMaxJsonDepth = 64;                            // nested arrays and objects
// Every length (points, targets, sole rectangles, tolerances) is within +-kMaxLength metres.
constexpr double kMaxLength = 1000;

// The bytes of a file of at most `max_bytes`; anything else is an InputError naming the file.
std::string read_input_file(const std::string& path, std::size_t max_bytes);

// Parses a JSON file (read_input_file, then parse_json_text).
Json read_json_file(const std::string& path);
// Parses JSON text within the limits above; `where` names it in messages.
Json parse_json_text(std::string_view text, const std::string& where);
// The same with `filter`, a parser callback (nlohmann's: it sees each event with its depth, and
// returning false discards the value), called after the depth limit's own check. An exception
// it throws is passed on.
Json parse_json_text(std::string_view text, const std::string& where, const Json::parser_callback_t& filter);
// A path that one file names, as seen from the working directory: an absolute one as it is, a
// relative one from `dir`, the folder of the file that names it.
std::string relative_to(const std::string& dir, const std::string& path);

// Where a value sits, for messages: "profile.json: soles[1].x".
std::string key_path(const std::string& where, std::string_view key);
// A value for a message: on one line, cut short when long.
std::string shown(const Json& value);
// A number as a reader writes it (1e+300, not 300 digits), and "from 0 to 1000".
std::string number_text(double v);
std::string range_words(double low, double high);

// Rejects keys of `object` that are not in `allowed`, and a value that is not an object.
void require_object(const Json& object, const std::string& where, std::initializer_list<std::string_view> allowed);
const Json& required(const Json& object, std::string_view key, const std::string& where);
// The array at `value` (an InputError otherwise); `what` says what its elements are.
const Json& array(const Json& value, const std::string& where, std::string_view what);

double finite_number(const Json& value, const std::string& where);
double number_within(const Json& value, const std::string& where, double low, double high);
std::string text(const Json& value, const std::string& where);
// A switch spelt as one of two words: true for `yes`, false for `no`, anything else refused.
bool either(const Json& value, const std::string& where, std::string_view yes, std::string_view no);
Vec3 vec3(const Json& value, const std::string& where);  // a point: each coordinate within +-kMaxLength
Json points_json(const std::vector<Vec3>& points);       // [[x, y, z], ...], what vec3 reads back
// [low, high], low < high, both within [minimum, maximum].
Vec2 interval(const Json& value, const std::string& where, double minimum = -kMaxLength, double maximum = kMaxLength);
// An integer within [minimum, maximum], read at full width (a fraction or an out-of-range value
// is refused, never narrowed or wrapped).
long long integer_within(const Json& value, const std::string& where, long long minimum, long long maximum);

// object[key] into `field` when the key is there, as an integer within [minimum, maximum].
template <class Integer>
void read_integer(const Json& object, std::string_view key, const std::string& where, long long minimum,
                  long long maximum, Integer& field) {
  if (std::cmp_less(minimum, std::numeric_limits<Integer>::min()) || std::cmp_greater(maximum, std::numeric_limits<Integer>::max()))
    throw std::logic_error("read_integer: the range does not fit the field");
  const auto it = object.find(key);
  if (it != object.end()) field = static_cast<Integer>(integer_within(*it, key_path(where, key), minimum, maximum));
}

}  // namespace jointly
