#include "cli_common.hpp"

#include <jointly/core/error.hpp>

#include <cmath>
#include <cstdlib>

namespace jointly {

void add_robot_options(CLI::App& command, RobotOptions& options) {
  command.add_option("--robot", options.robot, "'hrp2' (built in) or a URDF file")->capture_default_str();
  command.add_option("--profile", options.profile, "robot profile (JSON): hand, soles, postures, default gains");
}

Robot load_robot(const RobotOptions& options) {
  return load_robot(options.robot, options.profile.empty() ? std::nullopt : std::optional(options.profile));
}

double parse_number(const std::string& text, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw InputError(where + ": '" + text + "' is not a finite number");
  return v;
}

Vec3 parse_point(const std::vector<std::string>& xyz, const std::string& where) {
  if (xyz.size() != 3) throw InputError(where + ": expected three numbers X Y Z");
  return {parse_number(xyz[0], where), parse_number(xyz[1], where), parse_number(xyz[2], where)};
}

Json json_of(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

}  // namespace jointly
