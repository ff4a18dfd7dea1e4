// HRP-2 reaching past obstacles and past its own body (core/clearance.hpp). Each obstacle scenario
// is one the straight reach (clearances measured, not avoided) collides in; with avoidance no cycle
// of any scenario penetrates, the COM stays in the polygon and the left sole held. The same for
// targets that drag the right arm across the body, to the left hip and behind the back.
#include "support/hrp2_episodes.hpp"

#include <jointly/fitness/fitness.hpp>

#include <gtest/gtest.h>

namespace jointly {
namespace {

struct ObstacleScenario {
  std::string name;
  Vec3 target;
  std::vector<Shape> obstacles;
};

Shape bar(const Vec3& a, const Vec3& b, double radius) { return capsule(a, b, radius); }
Shape block(const Vec3& centre, const Vec3& size) { return box(centre, Mat3::Identity(), size / 2); }

// The hand starts at (0.076, -0.342, 0.626) in half-sitting. A sphere a little off the straight
// line from there to the target, at `along` of the way; bars across the way and a post beside it;
// table tops with the target under them; a box on the floor in front of the feet with a low
// target behind it.
std::vector<ObstacleScenario> scenarios() {
  const Vec3 hand(0.076, -0.342, 0.626);
  auto on_the_way = [&hand](const Vec3& target, double along, const Vec3& aside, double radius) {
    return sphere(hand + along * (target - hand) + aside, radius);
  };
  const Vec3 up(0, 0, 0.03), left(0, 0.03, 0);
  return {
      {"sphere_chest_height", {0.35, -0.2, 0.8}, {on_the_way({0.35, -0.2, 0.8}, 0.5, up, 0.05)}},
      {"sphere_forward", {0.4, -0.3, 0.6}, {on_the_way({0.4, -0.3, 0.6}, 0.5, up, 0.05)}},
      {"sphere_forward_late", {0.4, -0.3, 0.6}, {on_the_way({0.4, -0.3, 0.6}, 0.6, left, 0.06)}},
      {"sphere_high", {0.3, -0.1, 0.9}, {on_the_way({0.3, -0.1, 0.9}, 0.6, left, 0.06)}},
      {"sphere_low", {0.35, -0.35, 0.4}, {on_the_way({0.35, -0.35, 0.4}, 0.6, left, 0.06)}},
      {"sphere_across", {0.3, -0.05, 0.7}, {on_the_way({0.3, -0.05, 0.7}, 0.6, left, 0.06)}},
      {"sphere_knee_height", {0.25, -0.25, 0.25}, {on_the_way({0.25, -0.25, 0.25}, 0.6, left, 0.06)}},
      {"bar_across", {0.35, -0.2, 0.8}, {bar({0.22, -0.6, 0.74}, {0.22, 0.0, 0.74}, 0.02)}},
      {"bar_upright", {0.4, -0.3, 0.6}, {bar({0.24, -0.32, 0.35}, {0.24, -0.32, 0.75}, 0.025)}},
      {"bar_slanted", {0.3, -0.1, 0.9}, {bar({0.1, -0.3, 0.8}, {0.3, -0.1, 0.7}, 0.03)}},
      {"post_beside", {0.3, -0.05, 0.65}, {bar({0.2, -0.22, 0.3}, {0.2, -0.22, 1.0}, 0.03)}},
      {"under_table", {0.3, -0.25, 0.45}, {block({0.45, -0.25, 0.6}, {0.4, 0.6, 0.04})}},
      {"under_table_inwards", {0.35, -0.15, 0.5}, {block({0.5, -0.2, 0.62}, {0.4, 0.7, 0.03})}},
      {"under_low_table", {0.3, -0.3, 0.35}, {block({0.45, -0.3, 0.5}, {0.4, 0.5, 0.04})}},
      {"behind_floor_box", {0.4, -0.15, 0.1}, {block({0.27, -0.15, 0.2}, {0.08, 0.3, 0.4})}},
  };
}

class Hrp2Obstacles : public ::testing::Test {
 protected:
  const testing::Hrp2Stance& stance = testing::hrp2();

  struct Run {
    Episode episode;
    double min_clearance = std::numeric_limits<double>::infinity();  // over every cycle observed
    double min_margin = std::numeric_limits<double>::infinity();
    double max_slip = 0;
  };

  // paper_leg: the paper's support leg, which pulls from the start, instead of the profile's.
  Run run(const Task& task, bool avoid, bool paper_leg = false) const {
    Controller c = stance_controller(stance.robot, stance.q0, stance.robot.default_gains);
    if (paper_leg) c.carriers_wait_for_stall = false;
    c.clearance.avoid = avoid;
    c.clearance.self_collision = true;
    Run r;
    EpisodeOptions options;
    r.episode = run_episode(stance.robot.model, c, stance.q0, task, options, [&r](const CycleState& s) {
      r.min_clearance = std::min({r.min_clearance, s.clearance.min_obstacle, s.clearance.min_self});
      r.min_margin = std::min(r.min_margin, s.agents.shared.support.edge_distance);
      for (const HoldError& e : s.holds.errors) r.max_slip = std::max(r.max_slip, e.position);
    });
    return r;
  }
};

TEST_F(Hrp2Obstacles, StraightReachCollidesAndTheAgentsGoRoundWithoutTouching) {
  int reached = 0;
  for (const ObstacleScenario& s : scenarios()) {
    Task task = point_task(s.target);
    task.obstacles = s.obstacles;
    const Run straight = run(task, false);
    EXPECT_EQ(straight.episode.outcome, Outcome::collided) << s.name;
    EXPECT_LT(straight.episode.min_clearance_obstacles, 0) << s.name;
    const Run avoiding = run(task, true);
    EXPECT_GT(avoiding.min_clearance, 0) << s.name << ": " << outcome_name(avoiding.episode.outcome);
    EXPECT_NE(avoiding.episode.outcome, Outcome::collided) << s.name;
    EXPECT_GT(avoiding.min_margin, 0) << s.name;
    EXPECT_LT(avoiding.max_slip, 1e-3) << s.name;
    reached += avoiding.episode.outcome == Outcome::reached;
  }
  EXPECT_GE(reached, 13);
}

// Targets near the robot's own body. With the clearances measured but not acted on, the arm goes
// into the body on three of them (on five before the agents' acceleration limit, which slows the
// first cycles); with self-collision avoidance no cycle penetrates, and every target is reached.
TEST_F(Hrp2Obstacles, SelfCollisionTargetsAcrossTheBodyToTheLeftHipAndBehindTheBack) {
  const std::vector<Vec3> targets = {{0.13, 0.1, 0.9},  {0.16, 0.2, 0.9},  {0.12, 0.0, 0.75}, {0.05, 0.2, 0.7},
                                     {0.12, 0.15, 0.62}, {0.0, 0.22, 0.62}, {-0.15, 0.1, 0.75}};
  int penetrated = 0;
  for (const Vec3& target : targets) {
    const std::string what = "towards " + std::to_string(target.x()) + " " + std::to_string(target.y()) + " " +
                             std::to_string(target.z());
    const Run straight = run(point_task(target), false);
    penetrated += straight.episode.outcome == Outcome::collided;
    const Run avoiding = run(point_task(target), true);
    EXPECT_GT(avoiding.min_clearance, 0) << what;
    EXPECT_EQ(avoiding.episode.outcome, Outcome::reached) << what << ": " << outcome_name(avoiding.episode.outcome);
    EXPECT_GT(avoiding.min_margin, 0) << what;
  }
  EXPECT_GE(penetrated, 3);
}

TEST_F(Hrp2Obstacles, FarObstaclesChangeNothingBitForBit) {
  // Beyond the influence distance the clearance objective has no part: the same episode. With the
  // paper's support leg: the profile's waiting one pulls from the start in any task with obstacles.
  Task task = point_task({0.25, -0.15, 0.05});
  const Run plain = run(task, true, true);
  task.obstacles = {sphere({2, 2, 2}, 0.1), half_space({0, 0, 3}, {0, 0, -1})};
  const Run far = run(task, true, true);
  EXPECT_EQ(plain.episode.cycles, far.episode.cycles);
  EXPECT_EQ(plain.episode.final_distance, far.episode.final_distance);
  EXPECT_GT(far.episode.min_clearance_obstacles, 1.0);
}

// The evaluator's smallest clearance is the smallest of its episodes', measured here from every
// cycle; two of the three obstacles sit in the hand's way.
TEST_F(Hrp2Obstacles, AnEvaluationReportsTheSmallestClearanceOfItsEpisodes) {
  const Scenario scenario = read_scenario(Json::parse(R"({"name": "three obstacles", "tasks": [
      {"waypoints": [[0.35, -0.2, 0.8]], "obstacles": [{"kind": "sphere", "centre": [0.213, -0.271, 0.743], "radius": 0.05}]},
      {"waypoints": [[0.35, -0.2, 0.8]], "obstacles": [{"kind": "capsule", "a": [0.22, -0.6, 0.74], "b": [0.22, 0.0, 0.74], "radius": 0.02}]},
      {"waypoints": [[0.25, -0.15, 0.05]], "obstacles": [{"kind": "sphere", "centre": [2, 2, 2], "radius": 0.1}]}]})"),
                                              "three obstacles");
  const Evaluator evaluator(stance.robot, scenario, FitnessKind::energy);
  const Evaluation e = evaluator.evaluate(stance.robot.default_gains);
  double smallest = std::numeric_limits<double>::infinity();
  for (const EpisodeSpec& spec : evaluator.episodes())
    stance.run(spec.task, scenario.episode, spec.failed, [&smallest](const CycleState& s) {
      smallest = std::min({smallest, s.clearance.min_obstacle, s.clearance.min_self});
    });
  EXPECT_EQ(e.min_clearance, smallest);
  EXPECT_GT(e.min_clearance, 0);
  EXPECT_LT(e.min_clearance, ClearanceOptions{}.influence);  // the avoidance acted
  EXPECT_EQ(e.collided, 0);
  EXPECT_EQ(e.reached, 3);
}

// A collision scores as a miss, whatever the metric; the evaluation counts it and keeps the
// deepest penetration as its smallest clearance.
TEST_F(Hrp2Obstacles, ACollisionScoresAsAMiss) {
  const Evaluator evaluator(stance.robot, read_scenario(Json::parse(R"({"targets": [[0.3, -0.2, 0.6]]})"), "one"),
                            FitnessKind::energy);
  EpisodeResult reached{Outcome::reached, 0.001, {}, 0.02};
  reached.metrics.energy = 40;
  EpisodeResult collided{Outcome::collided, 0.1, {}, -0.004};
  collided.metrics.energy = 10;  // cheaper, but a failure
  const EpisodeResult no_obstacle{Outcome::reached, 0.001, {}, std::numeric_limits<double>::infinity()};
  const Evaluation e = evaluator.aggregate({reached, collided, no_obstacle});
  EXPECT_EQ(e.collided, 1);
  EXPECT_EQ(e.reached, 2);
  EXPECT_EQ(e.min_clearance, -0.004);
  EXPECT_DOUBLE_EQ(e.fitness, (40 + kMissPenalty + kMissPerMetre * 0.1 + 0) / 3);
}

}  // namespace
}  // namespace jointly
