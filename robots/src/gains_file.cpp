// Gains files: {"gains": {"joint": {"alpha_target": a, "alpha_com": b}}}, read over a robot's
// defaults and written back in the same form.
#include <jointly/robots/robot.hpp>

#include <jointly/core/error.hpp>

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

Gains read_gains(const Robot& robot, const std::string& path) {
  const Json json = read_json_file(path);
  if (!json.is_object()) throw InputError(path + ": expected an object with a \"gains\" key");
  return with_joint_gains(robot, robot.default_gains, required(json, "gains", path), key_path(path, "gains"));
}

Json gains_json(const Robot& robot, const Gains& gains) {
  Json j = Json::object();
  for (int i = 0; i < robot.model.size(); ++i)
    j[robot.model.joints[i].name] = {{"alpha_target", gains.alpha_target[i]}, {"alpha_com", gains.alpha_com[i]}};
  return j;
}

}  // namespace jointly
