#include <jointly/robots/json_input.hpp>

#include <jointly/core/error.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace jointly {
namespace {

std::string mebibytes(std::size_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

// Thrown from inside the parser when the text nests too deep, or an object repeats a key; turned
// into an InputError outside.
struct TooDeep {};
struct RepeatedKey {
  std::string path;  // of the repeated key, as key_path() writes it
};

std::string kind_of(const std::filesystem::file_status& status) {
  switch (status.type()) {
    case std::filesystem::file_type::fifo: return "a FIFO";
    case std::filesystem::file_type::socket: return "a socket";
    case std::filesystem::file_type::character: return "a character device";
    case std::filesystem::file_type::block: return "a block device";
    default: return "not a file";
  }
}

// "line L, column C" of the byte `offset` in `text` (both from 1): where the parser stopped.
std::string position_of(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  const std::string_view before = text.substr(0, offset);
  const std::size_t line = static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n')) + 1;
  const std::size_t line_start = before.rfind('\n') == std::string_view::npos ? 0 : before.rfind('\n') + 1;
  return "line " + std::to_string(line) + ", column " + std::to_string(offset - line_start);
}

// nlohmann's parse error in our words: what was found there and what was expected. Its own text
// reads "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error while
// parsing value - unexpected end of input; expected '[', '{', or a literal"; the line and column
// are said apart, from the error's byte.
std::string parse_problem(const std::string& what) {
  const std::size_t dash = what.find(" - ");
  if (dash == std::string::npos) return "unexpected text";
  std::string problem = what.substr(dash + 3);
  const std::string last_read = "; last read: ";
  if (const std::size_t at = problem.find(last_read); at != std::string::npos) problem.replace(at, last_read.size(), " near ");
  return problem;
}

}  // namespace

std::string read_input_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);  // follows symlinks; a loop is an error
  if (ec) throw InputError(path + ": cannot open the file (" + ec.message() + ")");
  if (std::filesystem::is_directory(status)) throw InputError(path + ": is a directory, not a file");
  // Opening a FIFO blocks until a writer comes, and a device can be endless: only regular files.
  if (!std::filesystem::is_regular_file(status)) throw InputError(path + ": is not a regular file (" + kind_of(status) + ")");
  // The file's size is known: one too large is refused unread, and the content takes its size once
  // instead of growing to it (twice the size, for a moment, at the last doubling).
  std::string content;
  if (const auto size = std::filesystem::file_size(path, ec); !ec) {
    if (size > max_bytes) throw InputError(path + ": larger than the limit of " + mebibytes(max_bytes));
    content.reserve(static_cast<std::size_t>(size));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file (" + std::strerror(errno) + ")");
  // Read in blocks up to the limit, so that a file that grows while it is read stops there.
  char block[1 << 16];
  while (in.read(block, sizeof block) || in.gcount() > 0) {
    content.append(block, static_cast<std::size_t>(in.gcount()));
    if (content.size() > max_bytes) throw InputError(path + ": larger than the limit of " + mebibytes(max_bytes));
  }
  if (in.bad()) throw InputError(path + ": cannot read the file");
  return content;
}

Json parse_json_text(std::string_view text, const std::string& where) { return parse_json_text(text, where, nullptr); }

Json parse_json_text(std::string_view text, const std::string& where, const Json::parser_callback_t& filter) {
  // Every array and object being read, innermost last: where it sits, and the keys met so far
  // (an object) or the elements begun so far (an array). The stack follows the parser's depth,
  // which every event gives: a container the filter discards sends no end event.
  struct Open {
    bool is_array = false;
    std::string path;
    std::vector<std::string> keys;
    std::size_t elements = 0;
  };
  std::vector<Open> open;
  std::string last_key;
  // The path of the next element of open.back(), counted as begun.
  const auto next_path = [&] {
    if (open.empty()) return std::string();
    Open& parent = open.back();
    if (parent.is_array) return parent.path + "[" + std::to_string(parent.elements++) + "]";
    return parent.path.empty() ? last_key : parent.path + "." + last_key;
  };
  const Json::parser_callback_t check = [&](int depth, Json::parse_event_t event, Json& parsed) {
    using Event = Json::parse_event_t;
    const auto level = static_cast<std::size_t>(depth);
    switch (event) {
      case Event::object_start:
      case Event::array_start: {
        if (depth >= kMaxJsonDepth) throw TooDeep{};
        if (open.size() > level) open.resize(level);
        std::string path = next_path();
        open.push_back({event == Event::array_start, std::move(path), {}, 0});
        break;
      }
      case Event::key: {
        if (open.size() > level) open.resize(level);
        last_key = parsed.get<std::string>();
        std::vector<std::string>& keys = open.back().keys;
        if (std::find(keys.begin(), keys.end(), last_key) != keys.end()) throw RepeatedKey{next_path()};
        keys.push_back(last_key);
        break;
      }
      case Event::value:
        if (open.size() > level) open.resize(level);
        if (!open.empty() && open.back().is_array) ++open.back().elements;
        break;
      case Event::object_end:
      case Event::array_end:
        break;
    }
    return !filter || filter(depth, event, parsed);
  };
  try {
    return Json::parse(text.begin(), text.end(), check);
  } catch (const TooDeep&) {
    throw InputError(where + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " arrays and objects");
  } catch (const RepeatedKey& r) {
    throw InputError(key_path(where, r.path) + ": the key appears twice in its object");
  } catch (const Json::parse_error& e) {
    throw InputError(where + ": " + position_of(text, e.byte) + ": not valid JSON: " + parse_problem(e.what()));
  } catch (const Json::out_of_range& e) {  // a number beyond double range: "number overflow parsing '1e400'"
    const std::string what = e.what();
    const std::size_t quote = what.find('\'');
    throw InputError(where + ": a number beyond the range of a double" + (quote == std::string::npos ? "" : " (" + what.substr(quote) + ")"));
  }
}

Json read_json_file(const std::string& path) { return parse_json_text(read_input_file(path, kMaxJsonBytes), path); }

std::string relative_to(const std::string& dir, const std::string& path) {
  if (std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(dir) / path).lexically_normal().string();
}

std::string key_path(const std::string& where, std::string_view key) {
  // "file.json: a.b[2].c": the file, then the path of keys inside it.
  if (where.find(": ") == std::string::npos) return where + ": " + std::string(key);
  if (!key.empty() && key.front() == '[') return where + std::string(key);
  return where + "." + std::string(key);
}

std::string shown(const Json& value) {
  constexpr std::size_t kShown = 60;
  std::string s = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  if (s.size() > kShown) s = s.substr(0, kShown) + "...";
  return s;
}

std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

std::string range_words(double low, double high) { return "from " + number_text(low) + " to " + number_text(high); }

void require_object(const Json& object, const std::string& where, std::initializer_list<std::string_view> allowed) {
  if (!object.is_object()) throw InputError(where + ": expected an object, got " + shown(object));
  for (const auto& [key, value] : object.items())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw InputError(key_path(where, key) + ": unknown key");
}

const Json& required(const Json& object, std::string_view key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(key_path(where, key) + ": missing");
  return *it;
}

const Json& array(const Json& value, const std::string& where, std::string_view what) {
  if (!value.is_array()) throw InputError(where + ": expected a list of " + std::string(what) + ", got " + shown(value));
  return value;
}

double finite_number(const Json& value, const std::string& where) {
  if (!value.is_number()) throw InputError(where + ": expected a number, got " + shown(value));
  const double v = value.get<double>();
  if (!std::isfinite(v)) throw InputError(where + ": not a finite number");
  return v;
}

double number_within(const Json& value, const std::string& where, double low, double high) {
  const double v = finite_number(value, where);
  if (v < low || v > high) throw InputError(where + ": must be " + range_words(low, high) + ", got " + shown(value));
  return v;
}

std::string text(const Json& value, const std::string& where) {
  if (!value.is_string()) throw InputError(where + ": expected a string, got " + shown(value));
  return value.get<std::string>();
}

bool either(const Json& value, const std::string& where, std::string_view yes, std::string_view no) {
  const std::string word = text(value, where);
  if (word != yes && word != no)
    throw InputError(where + ": '" + word + "' is neither \"" + std::string(yes) + "\" nor \"" + std::string(no) + "\"");
  return word == yes;
}

Vec3 vec3(const Json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 3) throw InputError(where + ": expected [x, y, z], got " + shown(value));
  Vec3 v;
  for (int k = 0; k < 3; ++k) v[k] = number_within(value[k], where + "[" + std::to_string(k) + "]", -kMaxLength, kMaxLength);
  return v;
}

Json points_json(const std::vector<Vec3>& points) {
  Json list = Json::array();
  for (const Vec3& p : points) list.push_back({p.x(), p.y(), p.z()});
  return list;
}

long long integer_within(const Json& value, const std::string& where, long long minimum, long long maximum) {
  if (!value.is_number_integer()) throw InputError(where + ": expected an integer, got " + shown(value));
  // An unsigned value beyond long long is above any maximum; the others are read at full width.
  const bool too_big = value.is_number_unsigned() && value.get<unsigned long long>() > static_cast<unsigned long long>(maximum);
  if (too_big || value.get<long long>() < minimum || value.get<long long>() > maximum)
    throw InputError(where + ": must be an integer from " + std::to_string(minimum) + " to " + std::to_string(maximum) +
                     ", got " + shown(value));
  return value.get<long long>();
}

Vec2 interval(const Json& value, const std::string& where, double minimum, double maximum) {
  if (!value.is_array() || value.size() != 2) throw InputError(where + ": expected [low, high], got " + shown(value));
  const Vec2 v{number_within(value[0], where + "[0]", minimum, maximum), number_within(value[1], where + "[1]", minimum, maximum)};
  if (!(v[0] < v[1])) throw InputError(where + ": low must be below high, got " + shown(value));
  return v;
}

}  // namespace jointly
