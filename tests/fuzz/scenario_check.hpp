// What a loaded scenario promises (the scenario and run config targets both check it).
#pragma once

#include "fuzz_support.hpp"

#include <jointly/fitness/scenario.hpp>
#include <jointly/fitness/task_file.hpp>

namespace jointly::fuzz {

inline void check_scenario(const Scenario& s) {
  require(!s.targets.empty() || !s.tasks.empty(), "a scenario has targets or tasks");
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
