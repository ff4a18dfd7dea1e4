// Gains files: {"gains": {"joint": {"alpha_target": a, "alpha_com": b}}}, read over a robot's
// defaults and written back in the same form.
#include <jointly/robots/robot.hpp>

#include <jointly/core/error.hpp>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <utility>

namespace jointly {

double gain(const Json& value, const std::string& where) { return number_within(value, where, 0, kMaxGain); }

Gains with_joint_gains(const Robot& robot, Gains gains, const Json& joints, const std::string& where) {
  if (!joints.is_object()) throw InputError(where + ": expected {joint: {alpha_target, alpha_com}}");
  for (const auto& [name, g] : joints.items()) {
    const std::string at = key_path(where, name);
    const int i = robot.model.joint_index(name);
    if (i < 0) throw InputError(at + ": no joint of that name in the robot");
    require_object(g, at, {"alpha_target", "alpha_com"});
    for (auto [key, target] : {std::pair{"alpha_target", &gains.alpha_target}, std::pair{"alpha_com", &gains.alpha_com}}) {
      if (!g.contains(key)) continue;
      (*target)[i] = gain(g[key], key_path(at, key));
    }
  }
  return gains;
}

namespace {

// "front.json#3": member 3 of a Pareto front's "members"; any other path is a file of its own
// (a '#' followed by anything but digits is part of a file name), and so is a path that names an
// existing file: "g#1" is the file g#1 where there is one, member 1 of g otherwise.
std::optional<std::pair<std::string, std::string>> front_member(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return std::nullopt;
  const auto hash = path.rfind('#');
  if (hash == std::string::npos || hash + 1 == path.size()) return std::nullopt;
  const std::string index = path.substr(hash + 1);
  if (!std::all_of(index.begin(), index.end(), [](char c) { return c >= '0' && c <= '9'; })) return std::nullopt;
  return std::pair{path.substr(0, hash), index};
}

}  // namespace

Gains read_gains(const Robot& robot, const std::string& path) {
  std::string file = path;
  const auto member = front_member(path);
  if (member) file = member->first;
  Json json = read_json_file(file);
  if (member) {
    if (!json.is_object()) throw InputError(file + ": expected a Pareto front, an object with a \"members\" list");
    const Json& members = array(required(json, "members", file), key_path(file, "members"), "front members");
    const std::string& index = member->second;
    if (index.size() > 9 || std::stoul(index) >= members.size())
      throw InputError(path + ": no member " + index + " in the front (" + std::to_string(members.size()) +
                       " members, #0 to #" + std::to_string(static_cast<long>(members.size()) - 1) + ")");
    json = members[std::stoul(index)];
    file = key_path(file, "members[" + index + "]");
  }
  if (!json.is_object()) throw InputError(file + ": expected an object with a \"gains\" key");
  return with_joint_gains(robot, robot.default_gains, required(json, "gains", file), key_path(file, "gains"));
}

Json gains_json(const Robot& robot, const Gains& gains) {
  Json j = Json::object();
  for (int i = 0; i < robot.model.size(); ++i)
    j[robot.model.joints[i].name] = {{"alpha_target", gains.alpha_target[i]}, {"alpha_com", gains.alpha_com[i]}};
  return j;
}

}  // namespace jointly
