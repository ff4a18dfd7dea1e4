// The HRP-2 gain problem on a few targets: what the optimiser tests and benchmarks run on.
#pragma once

#include <jointly/evolve/gain_problem.hpp>
#include <jointly/robots/robot.hpp>

#include <string>
#include <vector>

namespace jointly::testing {

inline Scenario few_targets(std::string name, std::vector<Vec3> targets, int max_cycles = 2000) {
  Scenario s;
  s.name = std::move(name);
  s.targets = std::move(targets);
  s.episode.max_cycles = max_cycles;
  return s;
}

// Holds the robot the problem refers to, so build it once and keep it.
struct Hrp2GainProblem {
  Hrp2GainProblem(const Scenario& scenario, FitnessKind kind)
      : problem(Evaluator(robot, scenario, kind)), default_genes(problem.genes(robot.default_gains)) {}
  Hrp2GainProblem(const Hrp2GainProblem&) = delete;

  Robot robot = load_robot("hrp2");
  GainProblem problem;
  Genes default_genes;  // the profile's default gains
};

}  // namespace jointly::testing
