#include <jointly/runs/episode_file.hpp>

#include <jointly/core/error.hpp>
#include <jointly/runs/output.hpp>

#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string_view>

namespace jointly {
namespace {

// The double whose shortest text is the widest, kMaxNumberChars: -DBL_MIN.
constexpr double kWidestNumber = -std::numeric_limits<double>::min();
constexpr std::size_t kMaxIntegerChars = 11;  // an int: -2147483648

// The shortest text that reads back as v; -0.0 as "-0.0", which a JSON reader takes for a double
// (it takes "-0" for the integer 0, and the sign would be lost).
void append_number(std::string& out, double v) {
  if (v == 0 && std::signbit(v)) {
    out += "-0.0";
    return;
  }
  char buffer[kMaxNumberChars];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  if (ec != std::errc()) throw std::logic_error("episode file: a number wider than kMaxNumberChars");
  out.append(buffer, end);
}

void append_integer(std::string& out, int v) {
  char buffer[kMaxIntegerChars];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  if (ec != std::errc()) throw std::logic_error("episode file: an integer wider than kMaxIntegerChars");
  out.append(buffer, end);
}

// One record's text, key by key, in the keys' alphabetical order (as the rest of the file).
class RecordText {
 public:
  RecordText(std::string& out, std::size_t index, const std::string& where) : out_(out), index_(index), where_(where) {}

  void key(std::string_view name) {
    out_ += first_ ? "{\"" : ",\"";
    first_ = false;
    out_.append(name).append("\":");
  }
  void number(std::string_view name, double v) {
    key(name);
    finite(v, name);
  }
  void integer(std::string_view name, int v) {
    key(name);
    append_integer(out_, v);
  }
  void numbers(std::string_view name, const double* v, std::size_t n) {
    key(name);
    list(v, n, name);
  }
  void point(std::string_view name, const Vec3& p) { numbers(name, p.data(), 3); }
  void points(std::string_view name, const std::vector<Vec3>& points) {
    key(name);
    out_ += '[';
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (k > 0) out_ += ',';
      list(points[k].data(), 3, name, k);
    }
    out_ += ']';
  }
  void end() { out_ += first_ ? "{}" : "}"; }

 private:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

  void list(const double* v, std::size_t n, std::string_view name, std::size_t outer = kNone) {
    out_ += '[';
    for (std::size_t k = 0; k < n; ++k) {
      if (k > 0) out_ += ',';
      finite(v[k], name, outer, k);
    }
    out_ += ']';
  }
  void finite(double v, std::string_view name, std::size_t outer = kNone, std::size_t inner = kNone) {
    if (!std::isfinite(v)) {
      std::string at = where_ + ": trace[" + std::to_string(index_) + "]." + std::string(name);
      for (std::size_t k : {outer, inner})
        if (k != kNone) at += "[" + std::to_string(k) + "]";
      throw InputError(at + " is not a finite number; nothing written");
    }
    append_number(out_, v);
  }

  std::string& out_;
  std::size_t index_;
  const std::string& where_;
  bool first_ = true;
};

// The document with every number at its widest.
void widen(Json& j) {
  if (j.is_number_float()) j = kWidestNumber;
  else if (j.is_number_unsigned()) j = std::numeric_limits<std::uint64_t>::max();
  else if (j.is_number_integer()) j = std::numeric_limits<std::int64_t>::min();
  else if (j.is_structured())
    for (Json& element : j) widen(element);
}

// Where the trace goes in the head's text: top-level keys alone are indented by two spaces, and
// no string holds a raw newline.
const std::string kTraceMark = "\n  \"trace\": null";
constexpr std::size_t kNullChars = 4;
const std::string kTraceOpen = "[\n    ", kTraceClose = "\n  ]";

}  // namespace

void body_positions(const Model& model, const Eigen::VectorXd& q, Data& data, std::vector<Vec3>& bodies) {
  set_configuration(model, data, q);
  forward_kinematics(model, data);
  bodies.clear();
  bodies.push_back(model.world_from_root.translation);
  for (const Frame& f : data.world_from_body) bodies.push_back(f.translation);
}

void append_cycle_text(std::string& out, const CycleRecord& r, const std::vector<Vec3>& bodies,
                       SpeedProfile::Mode speed_mode, std::size_t index, const std::string& where) {
  RecordText t(out, index, where);
  const bool speed = r.speed_gain.size() > 0;
  t.points("bodies", bodies);
  // Infinity: nothing measured, no key (JSON has no infinity).
  if (std::isfinite(r.clearance_obstacles)) t.number("clearance_obstacles", r.clearance_obstacles);
  if (std::isfinite(r.clearance_self)) t.number("clearance_self", r.clearance_self);
  t.point("com", r.com);
  t.number("com_distance", r.com_distance);
  if (speed) t.number("desired_speed", r.desired_speed);
  t.integer("detour", r.detour);
  t.number("gamma", r.gamma);
  t.point("hand", r.hand);
  t.number("hand_speed", r.hand_speed);
  t.numbers("q", r.q.data(), static_cast<std::size_t>(r.q.size()));
  // Central mode: the one K_s; distributed: every agent's K_s,i, in the joints' order.
  if (speed && speed_mode == SpeedProfile::Mode::central) t.number("speed_gain", r.speed_gain[0]);
  if (speed && speed_mode != SpeedProfile::Mode::central)
    t.numbers("speed_gains", r.speed_gain.data(), static_cast<std::size_t>(r.speed_gain.size()));
  t.number("support_margin", r.support_margin);
  t.number("target_distance", r.target_distance);
  t.integer("waypoint", r.waypoint);
  t.end();
}

std::size_t cycle_text_bound(const Model& model, bool speed_control, SpeedProfile::Mode speed_mode) {
  const auto n = static_cast<Eigen::Index>(model.size());
  CycleRecord widest{Eigen::VectorXd::Constant(n, kWidestNumber), Vec3::Constant(kWidestNumber), Vec3::Constant(kWidestNumber),
                     kWidestNumber, kWidestNumber, kWidestNumber, kWidestNumber, INT_MIN, INT_MIN, kWidestNumber,
                     kWidestNumber, Eigen::VectorXd(), kWidestNumber, kWidestNumber};
  if (speed_control) widest.speed_gain = Eigen::VectorXd::Constant(std::max<Eigen::Index>(n, 1), kWidestNumber);
  const std::vector<Vec3> bodies(make_data(model).world_from_body.size() + 1, Vec3::Constant(kWidestNumber));
  std::string text;
  append_cycle_text(text, widest, bodies, speed_mode, 0, "bound");
  return text.size();
}

std::size_t widest_text_size(const Json& document) {
  Json widest = document;
  widen(widest);
  return json_output_text(widest, "bound").size();
}

EpisodeSizeBound episode_size_bound(const Json& head, const Model& model, bool speed_control, SpeedProfile::Mode speed_mode) {
  Json document = head;
  document["trace"] = nullptr;
  return {widest_text_size(document) - kNullChars + kTraceOpen.size() + kTraceClose.size(),
          cycle_text_bound(model, speed_control, speed_mode) + kCycleSeparatorChars};
}

void write_episode_file(const std::string& path, const Json& head, const Model& model, const Episode& e,
                        SpeedProfile::Mode speed_mode) {
  Json document = head;
  document["trace"] = nullptr;
  const std::string text = json_output_text(document, path);
  const std::size_t at = text.find(kTraceMark);
  if (at == std::string::npos) throw std::logic_error("write_episode_file: the head's text has no trace");
  const std::size_t trace_at = at + kTraceMark.size() - kNullChars;
  stream_file_atomically(path, [&](std::ostream& out) {
    out.write(text.data(), static_cast<std::streamsize>(trace_at));
    Data data = make_data(model);
    std::vector<Vec3> bodies;
    std::string line;
    for (std::size_t k = 0; k < e.trace.size(); ++k) {
      line.assign(k == 0 ? kTraceOpen : ",\n    ");
      body_positions(model, e.trace[k].q, data, bodies);
      append_cycle_text(line, e.trace[k], bodies, speed_mode, k, path);
      out << line;
    }
    out << (e.trace.empty() ? "[]" : kTraceClose);
    out.write(text.data() + trace_at + kNullChars, static_cast<std::streamsize>(text.size() - trace_at - kNullChars));
  });
}

}  // namespace jointly
