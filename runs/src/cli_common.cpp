#include "cli_common.hpp"

#include <jointly/core/error.hpp>

#include <algorithm>
#include <cerrno>
#include <iostream>
#include <cmath>
#include <cstdlib>

namespace jointly {

void add_robot_options(CLI::App& command, RobotOptions& options) {
  command.add_option("--robot", options.robot, "'hrp2' (built in) or a URDF file; default: the profile's \"urdf\", else hrp2");
  command.add_option("--profile", options.profile, "robot profile (JSON): hand, soles, postures, default gains");
  command.add_option("--support-leg", options.support_leg,
                     "'always': the support leg pulls on the target from the start (the paper); 'on-stall': it keeps "
                     "the balance only, until the hand stalls (fewer joint reversals); default: the profile's");
  command.add_option("--turn-demand", options.turn_demand,
                     "rad: how much a joint must be asked to step against its last motion before it turns back; 0: at "
                     "once (the paper); default: the profile's")
      ->check(number_from(0, kMaxTurnDemand));
  command.add_option("--braking", options.braking,
                     "'on': every joint brakes for the target, no faster on its way than it could stop at its "
                     "acceleration limit; 'off': it speeds on until its gradient turns (the paper); default: the profile's");
}

Robot load_robot(const RobotOptions& options) {
  Robot robot = load_robot(options.robot, options.profile.empty() ? std::nullopt : std::optional(options.profile));
  for (const std::string& warning : robot.warnings) std::cerr << "warning: " << warning << "\n";
  if (!options.support_leg.empty()) robot.carriers_wait_for_stall = support_leg_waits(Json(options.support_leg), "--support-leg");
  if (options.turn_demand) robot.turn_demand = *options.turn_demand;
  if (!options.braking.empty()) robot.brakes_for_target = agents_brake(Json(options.braking), "--braking");
  return robot;
}

std::vector<std::string> input_files(const RobotOptions& options) {
  std::vector<std::string> files;
  if (!options.robot.empty() && options.robot != "hrp2") files.push_back(options.robot);
  if (!options.profile.empty()) files.push_back(options.profile);
  return files;
}

namespace {

// The number `text` spells, if it spells one and nothing else.
bool spelled_number(const std::string& text, double& v) {
  char* end = nullptr;
  v = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && std::isfinite(v);
}

}  // namespace

double parse_number(const std::string& text, const std::string& where, double low, double high) {
  double v = 0;
  if (!spelled_number(text, v)) throw InputError(where + ": '" + text + "' is not a finite number");
  if (v < low || v > high) throw InputError(where + ": " + text + " is not " + range_words(low, high));
  return v;
}

long long parse_integer(const std::string& text, const std::string& where, long long low, long long high) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || v < low || v > high)
    throw InputError(where + ": '" + text + "' is not an integer from " + std::to_string(low) + " to " + std::to_string(high));
  return v;
}

std::vector<std::string> comma_list(const std::string& text, const std::string& where) {
  std::vector<std::string> items;
  if (text.empty()) return items;
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw InputError(where + ": '" + text + "' has an empty item");
    if (std::find(items.begin(), items.end(), item) != items.end())
      throw InputError(where + ": '" + text + "' names " + item + " twice");
    items.push_back(item);
    if (comma == std::string::npos) return items;
    start = comma + 1;
  }
}

Vec3 parse_point(const std::vector<std::string>& xyz, const std::string& where) {
  if (xyz.size() != 3) throw InputError(where + ": expected three numbers X Y Z");
  Vec3 p;
  for (int k = 0; k < 3; ++k) p[k] = parse_number(xyz[k], where, -kMaxLength, kMaxLength);
  return p;
}

CLI::Validator number_from(double low, double high) {
  return {[low, high](std::string& text) -> std::string {
            double v = 0;
            if (!spelled_number(text, v) || v < low || v > high)
              return "must be a number " + range_words(low, high) + ", got '" + text + "'";
            return {};
          },
          "NUMBER " + range_words(low, high)};
}

CLI::Validator integer_from(long long low, long long high) {
  return {[low, high](std::string& text) -> std::string {
            char* end = nullptr;
            errno = 0;
            const long long v = std::strtoll(text.c_str(), &end, 10);
            if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || v < low || v > high)
              return "must be an integer from " + std::to_string(low) + " to " + std::to_string(high) + ", got '" + text + "'";
            return {};
          },
          "INTEGER from " + std::to_string(low) + " to " + std::to_string(high)};
}

Json json_of(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

void refuse_empty_values(CLI::App& app) {
  const CLI::Validator non_empty([](std::string& text) { return text.empty() ? std::string("must not be empty") : std::string(); }, "");
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; }))
    for (CLI::Option* option : command->get_options())
      if (option->get_type_size() != 0) option->check(non_empty);
}

}  // namespace jointly
