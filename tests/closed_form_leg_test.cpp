// The held leg's closed-form closure (hold.hpp, ClosedFormLeg): which legs have one, and that it
// lands where the general Newton iteration lands, with the foot where it is held as measured by a
// forward sweep from scratch.
#include <jointly/core/hold.hpp>
#include <jointly/robots/robot.hpp>

#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <functional>
#include <random>

namespace jointly {
namespace {

using testing::hrp2;

const HoldModel& left_hold(const Controller& c) { return c.holds.feet.at(0); }

Controller hrp2_controller(const Robot& robot) { return stance_controller(robot, hrp2().q0, robot.default_gains); }

// The held sole's error from a forward sweep of q from scratch: position, and the angle of the
// error rotation (Eigen's angle-axis, not the hold's formula).
std::pair<double, double> sole_error(const Robot& robot, const HoldModel& hold, const Eigen::VectorXd& q) {
  Data d = make_data(robot.model);
  set_configuration(robot.model, d, q);
  forward_kinematics(robot.model, d);
  const Frame sole = world_frame(robot.model, d, hold.body) * hold.sole_offset;
  const Eigen::AngleAxisd turn(Mat3(hold.world_pose.rotation * sole.rotation.transpose()));
  return {(sole.translation - hold.world_pose.translation).norm(), std::abs(turn.angle())};
}

TEST(ClosedFormLeg, Hrp2sHeldLegHasOne) {
  const Controller c = hrp2_controller(hrp2().robot);
  ASSERT_EQ(c.holds.feet.size(), 1u);
  EXPECT_TRUE(left_hold(c).closed_form.applies);
}

// Where the held leg is longest (ClosedFormLeg::knee_stretched, the knee's band in ask_carriers):
// the hip-to-ankle distance from a forward sweep peaks at a knee angle of 0, and HRP-2's knee bends
// to positive angles (limits -0.035 and 2.62 rad).
TEST(ClosedFormLeg, Hrp2sHeldKneeIsStretchedAtZeroAndBendsForward) {
  const Robot& robot = hrp2().robot;
  const Controller c = hrp2_controller(robot);
  const HoldModel& hold = left_hold(c);
  ASSERT_TRUE(hold.closed_form.applies);
  EXPECT_EQ(hold.closed_form.knee_stretched, 0.0);
  EXPECT_EQ(hold.closed_form.knee_bend, 1.0);
  const int hip = hold.leg[0], knee = hold.leg[3], ankle = hold.leg[4];
  auto hip_to_ankle = [&](double knee_angle) {
    Eigen::VectorXd q = hrp2().q0;
    q[knee] = knee_angle;
    Data d = make_data(robot.model);
    set_configuration(robot.model, d, q);
    forward_kinematics(robot.model, d);
    return (d.world_from_body[hip].translation - d.world_from_body[ankle].translation).norm();
  };
  EXPECT_GT(hip_to_ankle(0.0), hip_to_ankle(0.02));
  EXPECT_GT(hip_to_ankle(0.0), hip_to_ankle(-0.02));
}

// Each change breaks one of the conditions: the hip's axes no longer meet, the ankle's no longer
// meet, an axis reversed, the knee's and ankle's offsets no longer parallel, a rotated placement.
TEST(ClosedFormLeg, OtherLegsHaveNoneAndStillHoldTheirFoot) {
  const std::vector<std::pair<std::string, std::function<void(Model&)>>> changes = {
      {"hip roll offset", [](Model& m) { m.joints[m.joint_index("LLEG_JOINT1")].placement.translation.x() = 0.01; }},
      {"ankle roll offset", [](Model& m) { m.joints[m.joint_index("LLEG_JOINT5")].placement.translation.z() = -0.02; }},
      {"hip pitch about -y", [](Model& m) { m.joints[m.joint_index("LLEG_JOINT2")].axis = -Vec3::UnitY(); }},
      {"ankle forward of the knee", [](Model& m) { m.joints[m.joint_index("LLEG_JOINT4")].placement.translation.x() = 0.03; }},
      {"turned shank", [](Model& m) {
         m.joints[m.joint_index("LLEG_JOINT3")].placement.rotation = Eigen::AngleAxisd(0.1, Vec3::UnitZ()).toRotationMatrix();
       }},
  };
  for (const auto& [what, change] : changes) {
    SCOPED_TRACE(what);
    Robot robot = hrp2().robot;
    change(robot.model);
    finalize_model(robot.model);
    const Controller c = hrp2_controller(robot);
    EXPECT_FALSE(left_hold(c).closed_form.applies);
    // The Newton closure holds the foot instead.
    CycleState state = make_cycle_state(robot.model, hrp2().q0);
    for (int k = 0; k < 100; ++k) {
      control_cycle(robot.model, c, Vec3(0.25, -0.15, 0.05), state);
      const auto [position, angle] = sole_error(robot, left_hold(c), state.kinematics.q);
      ASSERT_LT(position, 1e-9) << "cycle " << k;
      ASSERT_LT(angle, 1e-9) << "cycle " << k;
    }
    EXPECT_GT((state.kinematics.q - hrp2().q0).lpNorm<Eigen::Infinity>(), 0.05);
  }
}

// A random walk of the hip carriers (the right leg) from the start posture, each step up to the
// speed limit over one period: after every step the closed form and the Newton iteration (the
// same hold without its closed form) start from the same angles, and must end at the same angles
// to 1e-9 rad with the sole within 1e-10 of where it is held.
TEST(ClosedFormLeg, LandsWhereNewtonLands) {
  const Robot& robot = hrp2().robot;
  const Model& model = robot.model;
  const Controller c = hrp2_controller(robot);
  const HoldModel& closed = left_hold(c);
  HoldModel newton = closed;
  newton.closed_form.applies = false;
  const std::vector<char> none(model.size(), 0);
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> step(-0.015, 0.015);
  Data walk = make_data(model);
  set_configuration(model, walk, hrp2().q0);
  forward_kinematics(model, walk);
  int compared = 0;
  double largest_leg_motion = 0;
  for (int k = 0; k < 300; ++k) {
    const Eigen::VectorXd q_before = walk.q;
    for (int j : closed.hips) move_joint(model, walk, j, step(rng));
    forward_kinematics(model, walk);
    Data by_newton = walk;
    const HoldResult a = restore_hold(model, walk, closed, {}, none, q_before, 1.0);
    const HoldResult b = restore_hold(model, by_newton, newton, {}, none, q_before, 1.0);
    if (!b.converged) {  // out of the leg's reach: the closed form must say so too
      EXPECT_FALSE(a.converged) << "step " << k;
      set_configuration(model, walk, q_before);
      forward_kinematics(model, walk);
      continue;
    }
    ASSERT_TRUE(a.converged) << "step " << k;
    for (int j : closed.leg) {
      ASSERT_NEAR(walk.q[j], by_newton.q[j], 1e-9) << model.joints[j].name << " at step " << k;
      largest_leg_motion = std::max(largest_leg_motion, std::abs(walk.q[j] - hrp2().q0[j]));
    }
    const auto [position, angle] = sole_error(robot, closed, walk.q);
    ASSERT_LT(position, 1e-10) << "step " << k;
    ASSERT_LT(angle, 1e-10) << "step " << k;
    ++compared;
  }
  EXPECT_GT(compared, 250);
  EXPECT_GT(largest_leg_motion, 0.05);  // the walk went somewhere
}

}  // namespace
}  // namespace jointly
