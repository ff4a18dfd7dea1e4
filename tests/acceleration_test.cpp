// The agents' acceleration limit (controller.hpp, JointModel::max_acceleration; HRP-2's profile:
// 3 rad/s^2). Checked on recorded episodes, from the joint angles alone: no free agent's step grows
// by more than a_max T^2 over its own last step in the same direction, and a step against the last
// one (or the first, from rest) is at most a_max T^2. Slowing down is never limited. The held left
// leg follows its closure and is not an agent of the step; a locked joint never moves.
#include "support/hrp2_episodes.hpp"

#include <jointly/core/task.hpp>
#include <jointly/robots/builtin.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

namespace jointly {
namespace {

using testing::hrp2;

struct Tally {
  int at_limit = 0;    // steps that grew by exactly a_max T^2: the limit bound them
  int braked = 0;      // steps that shrank by more than a_max T^2 in one cycle
  int checked = 0;
};

void check_episode(const Episode& e, const std::vector<int>& failed, const std::string& what, Tally& tally) {
  const Model& model = hrp2().robot.model;
  const Controller c = stance_controller(hrp2().robot, hrp2().q0, hrp2().robot.default_gains, failed);
  for (int i = 0; i < model.size(); ++i) {
    if (c.holds.held[i] || c.locked[i]) continue;
    const double speed_up = model.joints[i].max_acceleration * c.period * c.period;
    double last = 0;  // episodes start from rest
    for (std::size_t k = 1; k < e.trace.size(); ++k) {
      const double dq = e.trace[k].q[i] - e.trace[k - 1].q[i];
      const double bound = dq * last > 0 ? std::abs(last) + speed_up : speed_up;
      ASSERT_LE(std::abs(dq), bound * (1 + 1e-9) + 1e-15) << model.joints[i].name << " at cycle " << k << ", " << what;
      tally.at_limit += std::abs(dq) > bound * (1 - 1e-9) && std::abs(dq) > speed_up;
      tally.braked += std::abs(last) - std::abs(dq) > 2 * speed_up;
      ++tally.checked;
      last = dq;
    }
  }
}

TEST(Acceleration, NoAgentSpeedsUpFasterThanItsLimitAndBrakingIsFree) {
  ASSERT_EQ(hrp2().robot.model.joints[0].max_acceleration, 3.0);  // the profile's value
  Tally tally;
  const std::vector<Vec3> targets = {{0.25, -0.15, 0.05}, {0.3, -0.3, 0.8}, {0.45, -0.2, 0.7}, {0.15, -0.45, 1.0}};
  for (const Vec3& target : targets)
    for (const std::vector<std::string>& failed : {std::vector<std::string>{}, {"RARM_JOINT3"}, {"RLEG_JOINT3", "CHEST_JOINT0"}}) {
      const std::vector<int> locked = joint_indices(hrp2().robot, failed, "test");
      const Episode e = hrp2().reach(target, locked);
      check_episode(e, locked, "towards " + std::to_string(target.z()) + " with " + std::to_string(failed.size()) + " failed", tally);
    }
  Task circle;
  circle.waypoints = sample_circle({0.3, -0.2, 0.9}, {1, 0, 0}, 0.1, 0.03);
  check_episode(hrp2().reach(circle), {}, "circle", tally);
  // Not vacuous: the limit bounds many steps, and joints do slow down at once.
  EXPECT_GT(tally.at_limit, 1000) << tally.checked;
  EXPECT_GT(tally.braked, 20) << tally.checked;
}

// A profile's key sets every joint's limit; without it (a URDF robot) joints speed up at once.
TEST(Acceleration, TheProfileSetsTheLimitAndAUrdfAloneHasNone) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/hrp2.urdf") << builtin_hrp2_urdf();
  std::ofstream(dir + "/fast.json") << R"({"urdf": "hrp2.urdf", "max_acceleration": 12.5})";
  for (const JointModel& joint : load_robot("", dir + "/fast.json").model.joints) EXPECT_EQ(joint.max_acceleration, 12.5);
  for (const JointModel& joint : load_robot(dir + "/hrp2.urdf").model.joints) EXPECT_TRUE(std::isinf(joint.max_acceleration));
}

// The same for the turn demand: the profile's key, else the controller's default.
TEST(TurnDemand, TheProfileSetsItAndTheStanceControllerCarriesIt) {
  const std::string dir = ::testing::TempDir();
  // Files of its own: ctest runs the test above at the same time, and it writes hrp2.urdf.
  std::ofstream(dir + "/turn_demand_hrp2.urdf") << builtin_hrp2_urdf();
  std::ofstream(dir + "/at_once.json") << R"({"urdf": "turn_demand_hrp2.urdf", "turn_demand": 0})";
  const Robot at_once = load_robot("", dir + "/at_once.json"), urdf = load_robot(dir + "/turn_demand_hrp2.urdf");
  EXPECT_EQ(at_once.turn_demand, 0.0);
  EXPECT_EQ(urdf.turn_demand, kTurnDemand);
  EXPECT_EQ(stance_controller(at_once, Eigen::VectorXd::Zero(at_once.model.size()), at_once.default_gains).turn_demand, 0.0);
}

}  // namespace
}  // namespace jointly
