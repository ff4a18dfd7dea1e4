// HRP-2 standing in its start posture, and recorded episodes of it with the default gains: what
// the episode tests share.
#pragma once

#include "hrp2_robot.hpp"

#include <jointly/core/episode.hpp>
#include <jointly/robots/robot.hpp>

#include <string>
#include <utility>
#include <vector>

namespace jointly::testing {

struct Hrp2Stance {
  Hrp2Stance() = default;
  explicit Hrp2Stance(Robot r) : robot(std::move(r)) {}

  Robot robot = load_robot("hrp2");
  Eigen::VectorXd q0 = posture(robot, robot.start_posture);

  int joint(const std::string& name) const { return robot.model.joint_index(name); }

  // An episode with these options; reach() records it with the default options.
  Episode run(const Task& task, EpisodeOptions options, const std::vector<int>& failed = {},
              const CycleObserver& observe = nullptr) const {
    const Controller c = stance_controller(robot, q0, robot.default_gains, failed);
    return run_episode(robot.model, c, q0, task, options, observe);
  }
  Episode reach(const Task& task, const std::vector<int>& failed = {}, const CycleObserver& observe = nullptr) const {
    EpisodeOptions options;
    options.record = true;
    return run(task, options, failed, observe);
  }
  Episode reach(const Vec3& target, const std::vector<int>& failed = {}) const {
    return reach(point_task(target), failed);
  }
  Episode reach(const Vec3& target, const std::vector<std::string>& failed) const {
    return reach(target, joint_indices(robot, failed, "test"));
  }
};

// Loaded once for the whole test program.
inline const Hrp2Stance& hrp2() {
  static const Hrp2Stance stance;
  return stance;
}

// The same HRP-2 with the paper's support leg, which pulls on the target from the start
// (Controller::carriers_wait_for_stall false): for the tests whose episodes were chosen under
// that law because they stall, take detours or need the leg's veto.
inline const Hrp2Stance& hrp2_paper_leg() {
  static const Hrp2Stance stance(hrp2_robot(false));
  return stance;
}

}  // namespace jointly::testing
