// The motion metrics on a hand-computed case: a single pendulum turned at constant speed.
#include "support/hinge_model.hpp"
#include "support/hrp2_episodes.hpp"
#include "support/random_posture.hpp"

#include <jointly/core/controller.hpp>
#include <jointly/fitness/fitness.hpp>
#include <jointly/fitness/metrics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace jointly {
namespace {

constexpr double kMass = 2.0, kLength = 0.5, kPeriod = 0.005;

// One revolute joint about y at the origin; a point mass kLength along x from it. Turning by +q
// lowers the mass: z = -L sin q.
Model pendulum() { return testing::one_hinge("pendulum", Vec3::UnitY(), kMass, Vec3(kLength, 0, 0)); }

// Feeds the recorder the states of a motion through the given joint angles.
MotionMetrics measure(const Model& model, const std::vector<double>& angles) {
  const Controller c = make_controller(model, {0, Vec3(kLength, 0, 0)}, {}, {}, uniform_gains(model, 0, 0), kPeriod);
  MetricsRecorder recorder(model, kPeriod, point_task(Vec3::Zero()));
  for (double q : angles) {
    CycleState s = make_cycle_state(model, Eigen::VectorXd::Constant(1, q));
    sense(model, c, Vec3::Zero(), s);
    recorder.observe(s);
  }
  return recorder.metrics();
}

std::vector<double> sweep(double from, double to, int steps) {
  std::vector<double> q;
  for (int k = 0; k <= steps; ++k) q.push_back(from + (to - from) * k / steps);
  return q;
}

TEST(Metrics, PendulumLoweredAtConstantSpeed) {
  const Model model = pendulum();
  const double theta = 1.0;
  const int steps = 400;
  const MotionMetrics m = measure(model, sweep(0, theta, steps));
  const double delta = theta / steps, chord = 2 * kLength * std::sin(delta / 2);
  EXPECT_NEAR(m.time, steps * kPeriod, 1e-12);
  EXPECT_NEAR(m.distance, steps * chord, 1e-12);
  // Work against gravity: |delta U| = m g L sin(theta). Kinetic: from rest to v = chord / period,
  // 1/2 m v^2; then each cycle turns v by delta at the same speed, which a constant force does
  // with positive work m v^2 (1 - cos delta) / 4 (and as much negative).
  const double gravity_work = kMass * kGravity * kLength * std::sin(theta);
  const double v2 = std::pow(chord / kPeriod, 2);
  const double kinetic = 0.5 * kMass * v2 + (steps - 1) * 0.25 * kMass * v2 * (1 - std::cos(delta));
  EXPECT_NEAR(m.energy, gravity_work + kinetic, 1e-6 * gravity_work);
}

TEST(Metrics, GoingBackCostsAgainInsteadOfGivingBack) {
  const Model model = pendulum();
  std::vector<double> there_and_back = sweep(0, 0.5, 200);
  const std::vector<double> back = sweep(0.5, 0, 200);
  there_and_back.insert(there_and_back.end(), back.begin() + 1, back.end());
  const MotionMetrics one_way = measure(model, sweep(0, 0.5, 200));
  const MotionMetrics both = measure(model, there_and_back);
  // Lowering then lifting: the same gravity work twice; the reversal v -> -v costs 1/2 m v^2 again,
  // as the start from rest did, and the turning cycles cost the same in both halves.
  EXPECT_NEAR(both.energy, 2 * one_way.energy, 1e-6 * one_way.energy);
  EXPECT_NEAR(both.distance, 2 * one_way.distance, 1e-12);
}

TEST(Metrics, SmoothnessIsZeroForAStraightLineAtConstantSpeed) {
  // A prismatic joint along x moves the hand on a line at constant speed: no jerk at all.
  Model m;
  JointModel j;
  j.name = "slide";
  j.type = JointType::prismatic;
  j.axis = Vec3::UnitX();
  j.lower = -1;
  j.upper = 1;
  m.joints.push_back(j);
  m.bodies.push_back({1.0, Vec3::Zero()});
  finalize_model(m);
  const Controller c = make_controller(m, {0, Vec3::Zero()}, {}, {}, uniform_gains(m, 0, 0), kPeriod);
  MetricsRecorder recorder(m, kPeriod, point_task(Vec3::Zero()));
  for (double q : sweep(0, 0.1, 50)) {
    CycleState s = make_cycle_state(m, Eigen::VectorXd::Constant(1, q));
    sense(m, c, Vec3::Zero(), s);
    recorder.observe(s);
  }
  EXPECT_NEAR(recorder.metrics().smoothness, 0.0, 1e-6);
  EXPECT_NEAR(recorder.metrics().distance, 0.1, 1e-12);
  // Horizontal: no work against gravity; only the one acceleration from rest.
  EXPECT_NEAR(recorder.metrics().energy, 0.5 * std::pow(0.1 / 50 / kPeriod, 2), 1e-12);
}

// Four hinges on the root body, each with a unit mass: their steps are set one by one.
Model four_hinges() {
  Model m;
  m.name = "three hinges";
  for (const char* name : {"a", "b", "c", "d"}) {
    JointModel j;
    j.name = name;
    j.axis = Vec3::UnitY();
    j.lower = -3;
    j.upper = 3;
    m.joints.push_back(j);
    m.bodies.push_back({1.0, Vec3(kLength, 0, 0)});
  }
  finalize_model(m);
  return m;
}

TEST(Metrics, ChatterCountsReversalsOfSignificantSteps) {
  const Model model = four_hinges();
  // Per cycle steps, hand-counted. Joint a: +, +, - (a reversal), then a step below the 1e-4
  // threshold the other way (not a step: neither counted nor remembered), -, no reversal since the
  // last significant step was -, + (the second reversal), then still. Joint b alternates on
  // every cycle with steps just above the threshold: 7 reversals in 8 steps. Joint c turns twice
  // through near rest (steps below the threshold between): 2 reversals. Joint d does not move.
  const std::vector<double> a = {1e-3, 1e-3, -1e-3, 9e-5, -1e-3, 1e-3, 0, 0};
  const std::vector<double> b = {2e-4, -2e-4, 2e-4, -2e-4, 2e-4, -2e-4, 2e-4, -2e-4};
  const std::vector<double> c = {3e-3, 2e-3, 1e-3, -5e-5, -1e-3, -2e-3, 5e-5, 2e-3};
  const Controller controller =
      make_controller(model, {0, Vec3(kLength, 0, 0)}, {}, {}, uniform_gains(model, 0, 0), kPeriod);
  MetricsRecorder recorder(model, kPeriod, point_task(Vec3::Zero()));
  Eigen::VectorXd q = Eigen::VectorXd::Constant(4, 0.1);
  for (std::size_t k = 0; k <= a.size(); ++k) {
    if (k > 0) q += Eigen::Vector4d(a[k - 1], b[k - 1], c[k - 1], 0);
    CycleState s = make_cycle_state(model, q);
    sense(model, controller, Vec3::Zero(), s);
    recorder.observe(s);
  }
  const double seconds = a.size() * kPeriod;
  EXPECT_NEAR(recorder.metrics().chatter_worst_joint, 7 / seconds, 1e-9);  // joint b: 175 per second
  EXPECT_NEAR(recorder.metrics().chatter, (2 + 7 + 2 + 0) / 4.0 / seconds, 1e-9);
  EXPECT_EQ(recorder.worst_reversing_joint().joint, 1);  // b
  EXPECT_EQ(recorder.worst_reversing_joint().reversals, 7);
  EXPECT_EQ(MetricsRecorder(model, kPeriod, point_task(Vec3::Zero())).worst_reversing_joint().joint, -1);
}

TEST(Metrics, AMonotoneMotionHasNoChatter) {
  const MotionMetrics m = measure(pendulum(), sweep(0, 1.0, 400));
  EXPECT_EQ(m.chatter, 0.0);
  EXPECT_EQ(m.chatter_worst_joint, 0.0);
}

TEST(Metrics, PositiveWorkOfAVelocityChange) {
  const Vec3 v(0.3, -0.4, 0);  // 0.5 m/s
  EXPECT_NEAR(positive_work_to_change_velocity(2, Vec3::Zero(), v), 0.25, 1e-15);  // 1/2 m v^2
  EXPECT_NEAR(positive_work_to_change_velocity(2, v, 2 * v), 0.75, 1e-15);          // the rise of 1/2 m v^2
  EXPECT_EQ(positive_work_to_change_velocity(2, v, 0.5 * v), 0.0);                  // slowing down is free
  EXPECT_NEAR(positive_work_to_change_velocity(2, v, -v), 0.25, 1e-15);             // through rest and back
}

TEST(Fitness, AMissAlwaysScoresWorseThanAnyReach) {
  EpisodeResult reached{Outcome::reached, 0.005,
                        {.time = 20.0, .distance = 50.0, .energy = 9e4, .mean_path_deviation = 0.04, .chatter = 3.0}};
  EpisodeResult missed{Outcome::stalled, 0.011,
                       {.time = 0.1, .distance = 0.1, .energy = 0.1, .mean_path_deviation = 0.1, .chatter = 0.1}};
  for (FitnessKind k : kFitnessKinds) {
    // Even a mean over 1000 episodes with a single miss is worse than the worst possible reach.
    EXPECT_GT(episode_score(missed, k) / 1000, kReachedCap);
    EXPECT_LE(episode_score(reached, k), kReachedCap);
  }
  EXPECT_EQ(episode_score(reached, FitnessKind::time), 20.0);
  EXPECT_EQ(episode_score(reached, FitnessKind::distance), 50.0);
  EXPECT_EQ(episode_score(reached, FitnessKind::deviation), 0.04);
  EXPECT_EQ(episode_score(reached, FitnessKind::chatter), 3.0);
  // Closer misses are better.
  EpisodeResult closer = missed;
  closer.final_distance = 0.02;
  EpisodeResult farther = missed;
  farther.final_distance = 0.2;
  EXPECT_LT(episode_score(closer, FitnessKind::energy), episode_score(farther, FitnessKind::energy));
}

// Issue 6's bounds as a run scores them: an episode within both scores its metric, one beyond
// either kSmoothCap + (kReachedCap - kSmoothCap) e / (1 + e), e its excess over the bounds (each
// as a share of its bound): after every reach within them, and a reach still beats any miss.
TEST(Fitness, AReachBeyondTheChatterBoundsScoresBetweenTheSmoothReachesAndTheMisses) {
  const ChatterBounds bounds{0.5, 3};
  const EpisodeResult smooth{Outcome::reached, 0.005, {.time = 2.0, .chatter = 0.5, .chatter_worst_joint = 3}};
  EpisodeResult rough = smooth;
  rough.metrics.chatter = 0.6;              // 0.2 beyond
  rough.metrics.chatter_worst_joint = 4.5;  // 0.5 beyond
  EpisodeResult rougher = rough;
  rougher.metrics.chatter_worst_joint = 12;  // 3 beyond
  const EpisodeResult missed{Outcome::stalled, 0.011, {.time = 0.1}};
  EXPECT_EQ(episode_score(smooth, FitnessKind::time, bounds), 2.0);
  EXPECT_DOUBLE_EQ(episode_score(rough, FitnessKind::time, bounds), 5e4 + 5e4 * 0.7 / 1.7);
  EXPECT_DOUBLE_EQ(episode_score(rougher, FitnessKind::time, bounds), 5e4 + 5e4 * 3.2 / 4.2);
  EXPECT_EQ(episode_score(missed, FitnessKind::time, bounds), episode_score(missed, FitnessKind::time));
  // Even a mean over 1000 episodes with a single miss is worse than the roughest reach.
  rougher.metrics.chatter_worst_joint = 1e300;
  EXPECT_LE(episode_score(rougher, FitnessKind::time, bounds), kReachedCap);
  EXPECT_GT(episode_score(missed, FitnessKind::time, bounds) / 1000, kReachedCap);
  // A smooth reach's metric is capped below every rough one's score; without bounds nothing changes.
  EpisodeResult slow = smooth;
  slow.metrics.energy = 1e6;
  EXPECT_EQ(episode_score(slow, FitnessKind::energy, bounds), kSmoothCap);
  EXPECT_EQ(episode_score(slow, FitnessKind::energy), kReachedCap);
  EXPECT_EQ(episode_score(rough, FitnessKind::time), 2.0);
}

}  // namespace
}  // namespace jointly

namespace jointly {
namespace {

// The gravity torques read the moment derivatives that sense() kept from the agents' gradients.
// Checked against the derivative of the potential energy M g z_COM by central differences, and,
// bit for bit, against moment_derivative() computed afresh for every joint (what gravity_torques
// did before it reused the gradients' values).
TEST(Metrics, GravityTorquesAreThePotentialEnergysDerivativeFromTheGradientsOwnSweep) {
  const auto& h = testing::hrp2();
  const Model& model = h.robot.model;
  const Controller c = stance_controller(h.robot, h.q0, h.robot.default_gains);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = testing::random_posture(model, rng);
    CycleState s = make_cycle_state(model, q);
    sense(model, c, Vec3(0.3, -0.2, 0.6), s);
    Eigen::VectorXd torque(model.size());
    gravity_torques(model, s, torque);
    const double mass = s.agents.shared.total_mass;
    auto potential = [&](const Eigen::VectorXd& at) {
      Data d = make_data(model);
      set_configuration(model, d, at);
      forward_kinematics(model, d);
      return mass * kGravity * center_of_mass(model, d).z();
    };
    constexpr double kStep = 1e-6;
    for (int i = 0; i < model.size(); ++i) {
      EXPECT_EQ(torque[i], kGravity * moment_derivative(model, s.kinematics, s.agents, i).z()) << model.joints[i].name;
      Eigen::VectorXd plus = q, minus = q;
      plus[i] += kStep;
      minus[i] -= kStep;
      EXPECT_NEAR(torque[i], (potential(plus) - potential(minus)) / (2 * kStep), 1e-6) << model.joints[i].name;
    }
  }
}

}  // namespace
}  // namespace jointly
