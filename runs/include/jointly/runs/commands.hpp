// The jointly command line: each command registers its options on a CLI11 app and runs from them.
#pragma once

#include <CLI/CLI.hpp>

namespace jointly {

void add_robot_command(CLI::App& app);
void add_reach_command(CLI::App& app);
void add_evolve_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_certify_command(CLI::App& app);
void add_tolerance_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_sample_targets_command(CLI::App& app);
void add_study_command(CLI::App& app);

}  // namespace jointly
