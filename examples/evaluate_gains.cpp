// Evaluates a gains file on a scenario, as one candidate of an evolution run would be, and
// prints every metric averaged over the scenario's episodes.
//   evaluate_gains ROBOT.urdf PROFILE.json SCENARIO.json GAINS.json
#include <jointly/fitness/fitness.hpp>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: evaluate_gains ROBOT.urdf PROFILE.json SCENARIO.json GAINS.json\n";
    return 2;
  }
  try {
    const jointly::Robot robot = jointly::load_robot(argv[1], std::string(argv[2]));
    const jointly::Evaluator evaluator(robot, jointly::load_scenario(argv[3]), jointly::FitnessKind::energy);
    const jointly::Evaluation e = evaluator.evaluate(jointly::read_gains(robot, argv[4]));
    std::cout << "episodes " << e.episodes << "\nreached " << e.reached << "\n";
    const jointly::Json metrics = jointly::metrics_json(e.mean);
    for (const auto& [metric, value] : metrics.items()) std::cout << metric << " " << value << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "evaluate_gains: " << e.what() << "\n";
    return 2;
  }
}
