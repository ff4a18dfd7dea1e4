// The stance built once per scenario (with_gains) gives the controller that building it for each
// episode gave: same polygon, held feet, gains and locks, and the same episode bit for bit.
#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

namespace jointly {
namespace {

TEST(Stance, BuiltOnceGivesTheControllerBuiltPerEpisode) {
  const testing::Hrp2Stance& h = testing::hrp2();
  const Controller stance = stance_controller(h.robot, h.q0, h.robot.default_gains, {h.joint("CHEST_JOINT0")});
  Gains gains = uniform_gains(h.robot.model, 0.05, 0.02);
  gains.alpha_target[h.joint("RARM_JOINT3")] = 0.2;
  const std::vector<int> failed{h.joint("RARM_JOINT1"), h.joint("LLEG_JOINT2")};
  const Controller once = with_gains(stance, gains, failed);
  const Controller fresh = stance_controller(h.robot, h.q0, gains, failed);
  EXPECT_EQ(once.locked, fresh.locked);  // the stance's own lock is gone
  EXPECT_EQ(once.gains.alpha_target, fresh.gains.alpha_target);
  EXPECT_EQ(once.gains.alpha_com, fresh.gains.alpha_com);
  ASSERT_EQ(once.support.vertices.size(), fresh.support.vertices.size());
  for (std::size_t k = 0; k < once.support.vertices.size(); ++k) EXPECT_EQ(once.support.vertices[k], fresh.support.vertices[k]);
  ASSERT_EQ(once.holds.feet.size(), fresh.holds.feet.size());
  EXPECT_EQ(once.holds.held, fresh.holds.held);
  const Vec3 target(0.3, -0.3, 0.8);
  const Episode a = run_episode(h.robot.model, once, h.q0, target), b = run_episode(h.robot.model, fresh, h.q0, target);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.cycles, b.cycles);
  EXPECT_EQ(a.final_distance, b.final_distance);
  EXPECT_THROW(with_gains(stance, Gains{}), std::invalid_argument);  // gains of another model
}

}  // namespace
}  // namespace jointly
