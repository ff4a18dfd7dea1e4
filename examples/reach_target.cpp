// Loads a robot from its URDF (and optional profile), then lets its agents bring the hand to a
// target from the start posture, and prints how the episode ended.
//   reach_target ROBOT.urdf [PROFILE.json] X Y Z
#include <jointly/core/episode.hpp>
#include <jointly/core/error.hpp>
#include <jointly/robots/robot.hpp>

#include <iostream>
#include <optional>
#include <string>

int main(int argc, char** argv) {
  if (argc != 5 && argc != 6) {
    std::cerr << "usage: reach_target ROBOT.urdf [PROFILE.json] X Y Z\n";
    return 2;
  }
  try {
    const std::optional<std::string> profile = argc == 6 ? std::optional<std::string>(argv[2]) : std::nullopt;
    const jointly::Robot robot = jointly::load_robot(argv[1], profile);
    const jointly::Vec3 target(std::stod(argv[argc - 3]), std::stod(argv[argc - 2]), std::stod(argv[argc - 1]));
    const Eigen::VectorXd& q0 = jointly::posture(robot, robot.start_posture);
    const jointly::Controller controller = jointly::stance_controller(robot, q0, robot.default_gains);
    const jointly::Episode episode = jointly::run_episode(robot.model, controller, q0, target);
    std::cout << "robot " << robot.model.name << " (" << robot.model.size() << " joints)\n"
              << "outcome " << jointly::outcome_name(episode.outcome) << "\n"
              << "cycles " << episode.cycles << "\n"
              << "final_distance " << episode.final_distance << "\n";
    return episode.outcome == jointly::Outcome::reached ? 0 : 1;
  } catch (const std::exception& e) {  // jointly::InputError names the file and the key
    std::cerr << "reach_target: " << e.what() << "\n";
    return 2;
  }
}
