// What a loaded scenario promises (the scenario and run config targets both check it).
#pragma once

#include "fuzz_support.hpp"

#include <jointly/fitness/scenario.hpp>
#include <jointly/fitness/task_file.hpp>

namespace jointly::fuzz {

inline void check_scenario(const Scenario& s) {
  require(!s.targets.empty() || !s.tasks.empty() || s.sample.targets > 0, "a scenario has targets, tasks or sampled targets");
  require(s.sample.targets >= 0 && s.sample.heldout_targets >= 0, "sample counts are not negative");
  require(0 <= s.sample.failures_min && s.sample.failures_min <= s.sample.failures_max, "the failure count is an ordered range");
  require_finite(s.sample.low, "sample box");
  require_finite(s.sample.high, "sample box");
  require((s.sample.low.array() < s.sample.high.array()).all(), "the sample box is low below high");
  for (const Vec3& t : s.targets) require_finite(t, "target");
  for (const Task& t : s.tasks) {
    require(!t.waypoints.empty() && t.waypoints.size() <= kMaxTaskWaypoints, "a task has 1 to kMaxTaskWaypoints waypoints");
    for (const Vec3& w : t.waypoints) require_finite(w, "waypoint");
    require(t.switch_radius > 0, "the switching radius is positive");
  }
  require(s.episode.max_cycles >= 1, "max_cycles is at least 1");
  require_finite(s.episode.tolerance, "tolerance");
  require(s.episode.tolerance > 0, "tolerance is positive");
}

}  // namespace jointly::fuzz
