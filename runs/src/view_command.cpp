// `jointly view`: recorded episodes (reach --out) as one HTML page that plays them back in 3D,
// several overlaid on one time line (the same task under different gains, say).
//
// The page is self-contained: the episodes, the viewer script (runs/viewer/viewer.js) and the
// pinned three.js, inlined as data: URLs in an import map, so it opens offline. three.js is not
// part of the source tree: scripts/setup fetches it into a cache, found at JOINTLY_THREE_DIR
// (the environment, else the directory configured at build time).
#include "cli_common.hpp"

#include <jointly/core/error.hpp>
#include <jointly/fitness/scenario.hpp>
#include <jointly/robots/json_input.hpp>
#include <jointly/runs/commands.hpp>
#include <jointly/runs/episode_file.hpp>
#include <jointly/runs/episode_view.hpp>
#include <jointly/runs/output.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>

namespace jointly {

// runs/viewer/, embedded at build time.
std::string_view viewer_page_template();
std::string_view viewer_script();

namespace {

namespace fs = std::filesystem;

struct ViewCommand {
  std::vector<std::string> episode_files;
  std::string out_file;  // empty: the episode's path with .html (one episode only)
};

// Positions to 10 µm and readings to 1e-6: the page stays small and the picture is the same.
// (Dividing by a power of ten gives the double nearest the decimal: 0.3, not 0.30000000000000004.)
double rounded(double v, double per_unit) { return std::round(v * per_unit) / per_unit; }
constexpr double kPositionsPerMetre = 1e5, kReadingsPerUnit = 1e6;


void append_point(Json& out, const Vec3& p) {
  for (int k = 0; k < 3; ++k) out.push_back(rounded(p[k], kPositionsPerMetre));
}
Json rounded_point(const Vec3& p) {
  Json out = Json::array();
  append_point(out, p);
  return out;
}

// What an episode must hold; the message says what the file is not.
void require_episode(const Json& episode, const std::string& file) {
  if (!episode.is_object()) throw InputError(file + ": expected an episode (an object written by jointly reach --out)");
  for (const char* key : {"trace", "skeleton", "joints"})
    if (!episode.contains(key))
      throw InputError(key_path(file, key) + ": missing; not an episode written by jointly reach --out");
}

void require_length(const Json& list, std::size_t expected, const std::string& where, const std::string& because) {
  if (list.size() != expected)
    throw InputError(where + ": " + std::to_string(list.size()) + " entries, but " + because + " has " + std::to_string(expected));
}

struct Skeleton {
  Json bodies = Json::array(), parents = Json::array();
};

Skeleton read_skeleton(const Json& skeleton, const std::string& where) {
  Skeleton s;
  const std::string bodies_at = key_path(where, "bodies"), parents_at = key_path(where, "parents");
  const Json& bodies = array(required(skeleton, "bodies", where), bodies_at, "body names");
  const Json& parents = array(required(skeleton, "parents", where), parents_at, "parent indices");
  if (bodies.empty()) throw InputError(bodies_at + ": no body");
  require_length(parents, bodies.size(), parents_at, "skeleton.bodies");
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const std::string at = "[" + std::to_string(b) + "]";
    s.bodies.push_back(text(bodies[b], key_path(bodies_at, at)));
    s.parents.push_back(integer_within(parents[b], key_path(parents_at, at), -1, static_cast<long long>(bodies.size()) - 1));
  }
  return s;
}

// Where a parse is in the document's top-level "trace" array: its elements, the cycle records,
// are the values at depth 2 while it is open (nlohmann's callback depths: the document 0, its
// keys and values 1).
class TraceTracker {
 public:
  // Follows `event`; true when it starts or is one of the trace's records (at depth 2).
  bool in_record(int depth, Json::parse_event_t event, const Json& parsed) {
    using E = Json::parse_event_t;
    if (depth == 1 && event == E::key) key_ = parsed.get<std::string>();
    if (depth == 1 && (event == E::array_start || event == E::object_start)) {
      open_ = event == E::array_start && key_ == "trace";
      if (open_) records_ = 0;  // a repeated key: its last value is the one kept
    }
    if (depth == 1 && event == E::array_end) open_ = false;
    return open_ && depth == 2;
  }
  bool open() const { return open_; }
  std::size_t records() const { return records_; }
  std::size_t next() { return records_++; }  // the record that a value at depth 2 completes

 private:
  std::string key_;
  bool open_ = false;
  std::size_t records_ = 0;
};

// An episode file's document without its trace's records (the trace an empty array), and how
// many records the trace has: read without holding them.
Json episode_head(const std::string& content, const std::string& file, std::size_t& records) {
  TraceTracker trace;
  Json head = parse_json_text(content, file, [&trace](int depth, Json::parse_event_t event, Json& parsed) {
    if (!trace.in_record(depth, event, parsed)) return true;
    using E = Json::parse_event_t;
    if (event == E::object_start || event == E::array_start || event == E::value) {
      trace.next();
      return false;  // not built
    }
    return true;
  });
  records = trace.records();
  return head;
}

// The cycles the page keeps of a trace of `records`: all of them up to kMaxPageFrames, else
// kMaxPageFrames evenly spaced from the first to the last (frame k is record
// floor(k (records - 1) / (kMaxPageFrames - 1))).
class FrameSample {
 public:
  explicit FrameSample(std::size_t records) : records_(records), frames_(std::min(records, kMaxPageFrames)) {}
  bool kept(std::size_t record) {
    if (next_ >= frames_ || record != record_of(next_)) return false;
    ++next_;
    return true;
  }

 private:
  std::size_t record_of(std::size_t frame) const {
    return records_ <= kMaxPageFrames ? frame : frame * (records_ - 1) / (kMaxPageFrames - 1);
  }
  std::size_t records_, frames_, next_ = 0;
};

// The trace as the page reads it, read record by record from the file's text, each checked and
// then let go: per frame (see FrameSample), every body's position (flat x y z ...), the hand, the
// COM and the record's cycle, and the readings as one series per key, for every key that is a
// number in every record. Every record's lengths are checked against the skeleton and the joints.
Json read_frames(const std::string& content, const std::string& where, std::size_t records, std::size_t body_count,
                 std::size_t joint_count, Json& series) {
  if (records == 0) throw InputError(where + ": no cycle");
  FrameSample sample(records);
  Json bodies = Json::array(), hands = Json::array(), coms = Json::array(), cycles = Json::array();
  std::optional<std::set<std::string>> keys;  // numbers in every record so far
  std::map<std::string, std::vector<double>> readings;  // of the kept records, per key
  const auto read = [&](std::size_t k, const Json& cycle) {
    const std::string at = key_path(where, "[" + std::to_string(k) + "]");
    if (!cycle.is_object()) throw InputError(at + ": expected a cycle record, got " + shown(cycle));
    require_length(array(required(cycle, "q", at), key_path(at, "q"), "joint angles"), joint_count, key_path(at, "q"), "joints");
    const std::string bodies_at = key_path(at, "bodies");
    const Json& positions = array(required(cycle, "bodies", at), bodies_at, "body positions");
    require_length(positions, body_count, bodies_at, "skeleton.bodies");
    Json flat = Json::array();
    for (std::size_t b = 0; b < body_count; ++b) append_point(flat, vec3(positions[b], key_path(bodies_at, "[" + std::to_string(b) + "]")));
    Json hand = rounded_point(vec3(required(cycle, "hand", at), key_path(at, "hand")));
    Json com = rounded_point(vec3(required(cycle, "com", at), key_path(at, "com")));
    for (const char* key : {"gamma", "target_distance"}) finite_number(required(cycle, key, at), key_path(at, key));
    if (!keys) {
      keys.emplace();
      for (const auto& [key, value] : cycle.items())
        if (value.is_number()) keys->insert(key);
    }
    std::erase_if(*keys, [&](const std::string& key) { return !cycle.contains(key) || !cycle[key].is_number(); });
    if (!sample.kept(k)) return;
    bodies.push_back(std::move(flat));
    hands.push_back(std::move(hand));
    coms.push_back(std::move(com));
    cycles.push_back(k);
    for (const std::string& key : *keys)
      readings[key].push_back(rounded(finite_number(cycle[key], key_path(at, key)), kReadingsPerUnit));
  };
  TraceTracker trace;
  parse_json_text(content, where, [&](int depth, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    if (trace.in_record(depth, event, parsed)) {
      if (event == E::object_start || event == E::array_start) return true;  // built, then read at its end
      read(trace.next(), parsed);
      return false;  // let go
    }
    // Nothing else of the document is built: episode_head() has it.
    if (depth == 1 && !trace.open() && event != E::key && event != E::array_end) return false;
    return true;
  });
  // A key dropped after a record was kept has fewer readings; the ones left are in every record.
  for (const std::string& key : *keys) series[key] = std::move(readings[key]);
  return {{"bodies", std::move(bodies)}, {"hand", std::move(hands)}, {"com", std::move(coms)}, {"cycle", std::move(cycles)}};
}

Json floor_point(const Json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 2) throw InputError(where + ": expected [x, y], got " + shown(v));
  return {rounded(number_within(v[0], where + "[0]", -kMaxLength, kMaxLength), kPositionsPerMetre),
          rounded(number_within(v[1], where + "[1]", -kMaxLength, kMaxLength), kPositionsPerMetre)};
}

Json floor_polygon(const Json& points, const std::string& where) {
  Json out = Json::array();
  for (std::size_t k = 0; k < array(points, where, "[x, y] vertices").size(); ++k)
    out.push_back(floor_point(points[k], key_path(where, "[" + std::to_string(k) + "]")));
  return out;
}

}  // namespace

// The episode as the page reads it (viewer.js): source, robot, outcome, cycles, period, target,
// support_polygon and support_centre (when known), the skeleton's bodies and parents, records
// (the trace's length), frames {bodies: per frame x y z of every body in one list, hand, com,
// cycle: the record each frame is} and series {key: one number per frame}, for every key that is
// a number in every record (gamma, target_distance, and whatever the trace has besides, such as
// hand_speed or active_waypoint); waypoints when the episode has a task. Frames are every record,
// or kMaxPageFrames of them (FrameSample). Keys the page does not draw are left out.
Json view_data(const std::string& content, const std::string& file) {
  std::size_t records = 0;
  const Json episode = episode_head(content, file, records);
  require_episode(episode, file);
  const Skeleton skeleton = read_skeleton(episode["skeleton"], key_path(file, "skeleton"));
  const std::size_t joint_count = array(episode["joints"], key_path(file, "joints"), "joint names").size();
  Json view = {{"source", fs::path(file).filename().string()},
               {"robot", text(required(episode, "robot", file), key_path(file, "robot"))},
               {"outcome", text(required(episode, "outcome", file), key_path(file, "outcome"))},
               {"cycles", integer_within(required(episode, "cycles", file), key_path(file, "cycles"), 0, kMaxCycles)},
               {"period", number_within(required(episode, "period", file), key_path(file, "period"), 1e-9, 1000)},
               {"target", rounded_point(vec3(required(episode, "target", file), key_path(file, "target")))},
               {"support_polygon", floor_polygon(required(episode, "support_polygon", file), key_path(file, "support_polygon"))},
               {"bodies", skeleton.bodies},
               {"parents", skeleton.parents},
               {"series", Json::object()}};
  if (episode.contains("support_centre"))
    view["support_centre"] = floor_point(episode["support_centre"], key_path(file, "support_centre"));
  const std::string trace_at = key_path(file, "trace");
  array(episode["trace"], trace_at, "cycle records");
  view["records"] = records;
  view["frames"] = read_frames(content, trace_at, records, skeleton.bodies.size(), joint_count, view["series"]);
  if (const auto task = episode.find("task"); task != episode.end() && task->is_object() && task->contains("waypoints")) {
    const std::string at = key_path(key_path(file, "task"), "waypoints");
    Json waypoints = Json::array();
    for (std::size_t k = 0; k < array((*task)["waypoints"], at, "[x, y, z] points").size(); ++k)
      waypoints.push_back(rounded_point(vec3((*task)["waypoints"][k], key_path(at, "[" + std::to_string(k) + "]"))));
    view["waypoints"] = std::move(waypoints);
  }
  return view;
}

namespace {

// The pinned three.js as modules the page can import offline.
struct ThreeModules {
  std::string core, module, orbit_controls;
};

std::string three_directory() {
  const char* configured = std::getenv("JOINTLY_THREE_DIR");
  return configured != nullptr && *configured != '\0' ? configured : JOINTLY_THREE_DIR;
}

ThreeModules read_three() {
  const std::string directory = three_directory();
  const fs::path package = fs::path(directory) / "node_modules" / "three";
  const std::string missing = "three.js " JOINTLY_THREE_VERSION " not found in " + directory +
                              " (JOINTLY_THREE_DIR): run scripts/setup to fetch it";
  std::error_code ec;
  if (!fs::is_regular_file(package / "package.json", ec)) throw InputError(missing);
  const Json manifest = read_json_file((package / "package.json").string());
  const Json version = manifest.is_object() ? manifest.value("version", Json()) : Json();
  if (version != JOINTLY_THREE_VERSION)
    throw InputError((package / "package.json").string() + ": version: " + shown(version) +
                     ", jointly view needs " JOINTLY_THREE_VERSION ": run scripts/setup");
  constexpr std::size_t kMaxModuleBytes = std::size_t{16} << 20;
  const auto read = [&](const char* relative) { return read_input_file((package / relative).string(), kMaxModuleBytes); };
  ThreeModules three{read("build/three.core.js"), read("build/three.module.js"),
                     read("examples/jsm/controls/OrbitControls.js")};
  // three.module.js imports its core by a relative path, which a data: URL cannot resolve: it
  // gets the core's import-map name instead.
  const std::string relative = "'./three.core.js'", mapped = "'three/build/three.core.js'";
  std::size_t replaced = 0;
  for (std::size_t at = three.module.find(relative); at != std::string::npos; at = three.module.find(relative, at + mapped.size())) {
    three.module.replace(at, relative.size(), mapped);
    ++replaced;
  }
  if (replaced == 0) throw InputError((package / "build/three.module.js").string() + ": does not import ./three.core.js; not three.js " JOINTLY_THREE_VERSION);
  return three;
}

std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t k = 0; k < bytes.size(); k += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - k);
    std::uint32_t word = 0;
    for (std::size_t i = 0; i < 3; ++i) word = word << 8 | (i < n ? static_cast<unsigned char>(bytes[k + i]) : 0u);
    for (std::size_t i = 0; i < 4; ++i) out.push_back(i <= n ? kDigits[(word >> (18 - 6 * i)) & 63] : '=');
  }
  return out;
}

std::string module_url(std::string_view source) { return "data:text/javascript;base64," + base64(source); }

std::string import_map(const ThreeModules& three) {
  const Json map = {{"imports",
                     {{"three", module_url(three.module)},
                      {"three/build/three.core.js", module_url(three.core)},
                      {"three/addons/controls/OrbitControls.js", module_url(three.orbit_controls)}}}};
  return map.dump();
}

// JSON inside <script>: no '<' at all, so nothing in it can close the element.
std::string script_json(const Json& json, const std::string& where) {
  std::string text = json_output_text(json, where, -1), out;
  out.reserve(text.size());
  for (char c : text) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out;
}

// The template with each {{NAME}} replaced once; inserted text is not searched again.
std::string fill(std::string_view page, const std::vector<std::pair<std::string, std::string>>& parts) {
  std::string out;
  for (const auto& [name, text] : parts) {
    const std::string mark = "{{" + name + "}}";
    const std::size_t at = page.find(mark);
    if (at == std::string_view::npos) throw std::logic_error("viewer.html has no " + mark);
    out.append(page.substr(0, at)).append(text);
    page.remove_prefix(at + mark.size());
  }
  return out.append(page);
}

std::string out_file_of(const ViewCommand& c) {
  if (!c.out_file.empty()) return c.out_file;
  if (c.episode_files.size() > 1) throw InputError("--out: required with more than one episode");
  return fs::path(c.episode_files.front()).replace_extension(".html").string();
}

void run(const ViewCommand& c) {
  const std::string out_file = out_file_of(c);
  check_outputs({out_file}, c.episode_files);
  Json episodes = Json::array();
  for (const std::string& episode_file : c.episode_files)
    episodes.push_back(view_data(read_input_file(episode_file, kMaxEpisodeBytes), episode_file));
  const ThreeModules three = read_three();
  write_file_atomically(out_file, fill(viewer_page_template(), {{"IMPORT_MAP", import_map(three)},
                                                                {"EPISODES", script_json({{"episodes", episodes}}, out_file)},
                                                                {"VIEWER", std::string(viewer_script())}}));
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto options = std::make_shared<ViewCommand>();
  CLI::App* cmd = app.add_subcommand("view", "Write episodes (reach --out) as an HTML page that plays them back in 3D");
  cmd->add_option("episodes", options->episode_files, "episodes (JSON written by jointly reach --out); several are overlaid")
      ->required();
  cmd->add_option("--out", options->out_file, "the page to write (default, for one episode: its path with .html)");
  cmd->callback([options] { run(*options); });
}

}  // namespace jointly
