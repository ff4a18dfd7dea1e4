// The HRP-2 gain problem on a few targets: what the optimiser tests and benchmarks run on.
#pragma once

#include "hrp2_robot.hpp"

#include <jointly/evolve/gain_problem.hpp>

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
  // support_leg_waits: the built-in profile's support leg (true), or the paper's (false).
  Hrp2GainProblem(const Scenario& scenario, FitnessKind kind, bool support_leg_waits = true)
      : robot(hrp2_robot(support_leg_waits)), problem(Evaluator(robot, scenario, kind)), default_genes(problem.genes(robot.default_gains)) {}
  Hrp2GainProblem(const Hrp2GainProblem&) = delete;

  Robot robot;
  GainProblem problem;
  Genes default_genes;  // the profile's default gains
};

}  // namespace jointly::testing
