// Options and helpers shared by the commands.
#pragma once

#include <jointly/core/frame.hpp>
#include <jointly/robots/robot.hpp>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace jointly {

struct RobotOptions {
  std::string robot = "hrp2";
  std::string profile;
};

void add_robot_options(CLI::App& command, RobotOptions& options);
Robot load_robot(const RobotOptions& options);

// A number given on the command line; anything but a finite number is an InputError.
double parse_number(const std::string& text, const std::string& where);
Vec3 parse_point(const std::vector<std::string>& xyz, const std::string& where);

Json json_of(const Vec3& v);

}  // namespace jointly
