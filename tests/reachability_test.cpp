// The reachability oracle: every `reachable` answer re-verified here with the forward kinematics
// (hand, held sole, COM margin, limits, locked joints); far targets are `unknown`; the targets the
// controller reaches (the test grid of hrp2_reach_test.cpp) are certified.
#include <jointly/fitness/reachability.hpp>

#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

namespace jointly {
namespace {

Frame left_sole(const Robot& robot, const Eigen::VectorXd& q) {
  Data data = make_data(robot.model);
  set_configuration(robot.model, data, q);
  forward_kinematics(robot.model, data);
  const Sole& sole = robot.soles.at(1);
  EXPECT_EQ(sole.link, "LLEG_LINK5");
  return link_world_frame(robot.model, data, *robot.model.find_link(sole.link)) * Frame::Translation(sole.origin);
}

// The answer's posture, checked from scratch against what the oracle promises.
void expect_verified(const Reachability& r, const Vec3& target, const std::vector<int>& locked = {}) {
  const Robot& robot = testing::hrp2().robot;
  const Model& model = robot.model;
  const Eigen::VectorXd& q = r.posture;
  ASSERT_EQ(q.size(), model.size());
  Data data = make_data(model);
  set_configuration(model, data, q);
  forward_kinematics(model, data);
  EXPECT_LE((world_point(model, data, robot.hand) - target).norm(), 0.01);
  const Frame held = left_sole(robot, testing::hrp2().q0), now = left_sole(robot, q);
  EXPECT_LE((now.translation - held.translation).norm(), 1e-6);
  const Mat3 turn = now.rotation.transpose() * held.rotation;
  EXPECT_GT(turn.trace(), 1.0);  // under 90 degrees, so that the skew part measures the angle
  EXPECT_LE(0.5 * Vec3(turn(2, 1) - turn(1, 2), turn(0, 2) - turn(2, 0), turn(1, 0) - turn(0, 1)).norm(), 1e-6);
  const SupportPolygon polygon = stance_controller(robot, testing::hrp2().q0, robot.default_gains).support;
  EXPECT_GE(support_geometry(polygon, center_of_mass(model, data).head<2>()).edge_distance, 0.01);
  for (int i = 0; i < model.size(); ++i) {
    EXPECT_GE(q[i], model.joints[i].lower) << model.joints[i].name;
    EXPECT_LE(q[i], model.joints[i].upper) << model.joints[i].name;
  }
  for (int j : locked) EXPECT_EQ(q[j], testing::hrp2().q0[j]) << model.joints[j].name << " is locked and moved";
}

TEST(Reachability, CertifiesEveryTargetOfTheTestGrid) {
  // hrp2_reach_test.cpp's grid: the controller reaches all 36, so each is reachable.
  int certified = 0;
  for (double x : {0.15, 0.3, 0.45})
    for (double y : {-0.45, -0.2, 0.05})
      for (double z : {0.05, 0.35, 0.7, 1.0}) {
        const Vec3 target(x, y, z);
        const Reachability r = certify_reachable(testing::hrp2().robot, testing::hrp2().q0, {}, target);
        EXPECT_TRUE(r.reachable) << target.transpose() << ": best " << r.check.hand_distance << " m";
        if (!r.reachable) continue;
        ++certified;
        expect_verified(r, target);
      }
  EXPECT_EQ(certified, 36);
}

TEST(Reachability, LockedJointsStayWhereTheyStart) {
  // The controller reaches this target with these three agents failed (hrp2_reach_test.cpp).
  const Robot& robot = testing::hrp2().robot;
  const std::vector<int> locked = joint_indices(robot, {"CHEST_JOINT0", "RARM_JOINT2", "RARM_JOINT4"}, "test");
  const Vec3 target(0.3, -0.3, 0.35);
  const Reachability r = certify_reachable(robot, testing::hrp2().q0, locked, target);
  ASSERT_TRUE(r.reachable) << r.check.hand_distance;
  expect_verified(r, target, locked);
}

TEST(Reachability, WithManyLockedJointsEveryAnswerIsVerified) {
  // Twelve locked agents over the corners of the grid: some targets remain reachable, some not;
  // every answer of the oracle must still pass the check.
  const Robot& robot = testing::hrp2().robot;
  const std::vector<int> locked = joint_indices(
      robot, {"RLEG_JOINT0", "RLEG_JOINT3", "CHEST_JOINT0", "HEAD_JOINT1", "LARM_JOINT2", "RARM_JOINT0", "RARM_JOINT2",
              "RARM_JOINT3", "RARM_JOINT5", "LARM_JOINT0", "LARM_JOINT4", "HEAD_JOINT0"},
      "test");
  int reachable = 0;
  for (double x : {0.15, 0.45})
    for (double y : {-0.45, 0.05})
      for (double z : {0.05, 0.7}) {
        const Vec3 target(x, y, z);
        const Reachability r = certify_reachable(robot, testing::hrp2().q0, locked, target);
        if (!r.reachable) continue;
        ++reachable;
        expect_verified(r, target, locked);
      }
  EXPECT_GT(reachable, 0);
  EXPECT_LT(reachable, 8);
}

TEST(Reachability, FarOutsideTheWorkspaceIsUnknown) {
  const Vec3 target(5.0, -0.2, 0.7);  // 5 m in front: the arm spans well under 1.5 m
  const Reachability r = certify_reachable(testing::hrp2().robot, testing::hrp2().q0, {}, target);
  EXPECT_FALSE(r.reachable);
  EXPECT_GT(r.check.hand_distance, 3.5);
  EXPECT_EQ(r.starts_tried, 1 + OracleOptions{}.perturbed_starts + OracleOptions{}.random_starts);
}

TEST(Reachability, CheckPostureRejectsAMovedLockedJointAndALiftedFoot) {
  const Robot& robot = testing::hrp2().robot;
  const Eigen::VectorXd& q0 = testing::hrp2().q0;
  const int elbow = robot.model.joint_index("RARM_JOINT3"), knee = robot.model.joint_index("LLEG_JOINT3");
  Eigen::VectorXd q = q0;
  q[elbow] += 1e-9;
  const Vec3 target(0.3, -0.2, 0.7);
  EXPECT_FALSE(check_posture(robot, q0, {elbow}, q, target).locked_kept);
  EXPECT_TRUE(check_posture(robot, q0, {}, q, target).locked_kept);
  q = q0;
  q[knee] += 0.01;  // bends the left knee: the left sole leaves where it stood
  const PostureCheck c = check_posture(robot, q0, {}, q, target);
  EXPECT_GT(c.foot_position, 1e-4);
  EXPECT_FALSE(c.feasible(OracleOptions{}));
  EXPECT_TRUE(check_posture(robot, q0, {}, q0, target).feasible(OracleOptions{}));
}

}  // namespace
}  // namespace jointly
