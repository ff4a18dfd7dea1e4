// Options and helpers shared by the commands.
#pragma once

#include <jointly/core/frame.hpp>
#include <jointly/robots/robot.hpp>

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

namespace jointly {

struct RobotOptions {
  std::string robot;  // empty: the profile's "urdf", else hrp2
  std::string profile;
  std::string support_leg;  // "always" or "on-stall" (Controller::carriers_wait_for_stall); empty: the profile's
  std::optional<double> turn_demand;  // Controller::turn_demand (rad); none: the profile's
  std::string braking;  // "on" or "off" (Controller::brakes_for_target); empty: the profile's
};

void add_robot_options(CLI::App& command, RobotOptions& options);
Robot load_robot(const RobotOptions& options);
// The files the robot options name (the URDF, the profile), for check_outputs.
std::vector<std::string> input_files(const RobotOptions& options);

// A number given on the command line; anything but a finite number within [low, high] is an
// InputError naming `where` and the range.
double parse_number(const std::string& text, const std::string& where, double low, double high);
// An integer given on the command line, within [low, high]; an InputError naming `where` otherwise.
long long parse_integer(const std::string& text, const std::string& where, long long low, long long high);
// The items of a comma-separated list ("a,b,c"); none for "". An empty item ("a,,b", "a,", ",")
// or one given twice is an InputError naming `where` and the list.
std::vector<std::string> comma_list(const std::string& text, const std::string& where);
// A point X Y Z, each within +-kMaxLength.
Vec3 parse_point(const std::vector<std::string>& xyz, const std::string& where);

// Checks for CLI11 options: a finite number, or an integer (at full width), within a range that
// the message says in words.
CLI::Validator number_from(double low, double high);
CLI::Validator integer_from(long long low, long long high);

Json json_of(const Vec3& v);

// Every option of every command that takes a value refuses an empty one ("--out ''" is a slip,
// not a request for the default).
void refuse_empty_values(CLI::App& app);

}  // namespace jointly
