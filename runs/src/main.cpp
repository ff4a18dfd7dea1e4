// jointly: joint agents that move a humanoid's hand to a target without falling.
#include <jointly/core/error.hpp>
#include <jointly/runs/commands.hpp>

#include "cli_common.hpp"

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"jointly: one gradient-descent agent per joint (Lucidarme's distributed architecture)"};
  app.set_version_flag("--version", "jointly " JOINTLY_VERSION);
  app.require_subcommand(1);
  jointly::add_robot_command(app);
  jointly::add_reach_command(app);
  jointly::add_evolve_command(app);
  jointly::add_study_command(app);
  jointly::add_compare_command(app);
  jointly::add_certify_command(app);
  jointly::add_tolerance_command(app);
  jointly::add_view_command(app);
  jointly::add_sample_targets_command(app);
  jointly::refuse_empty_values(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "jointly: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const jointly::InputErrorReportedElsewhere&) {
    return 2;
  } catch (const jointly::InputError& e) {
    std::cerr << "jointly: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {  // a bug, not bad input: still one line, never an abort
    std::cerr << "jointly: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
