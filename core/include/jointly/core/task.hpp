// A task generalises the point target (paper, sections 5.2 and 5.3): an ordered list of
// waypoints whose last is the target, and how fast the hand should go. The agents are attracted
// by the first waypoint not yet passed; a waypoint counts as passed once the hand is within
// `switch_radius` of it, except the last, which uses the episode's tolerance.
#pragma once

#include <jointly/core/frame.hpp>
#include <jointly/core/speed.hpp>

#include <vector>

namespace jointly {

struct Task {
  std::vector<Vec3> waypoints;  // never empty; the last is the target
  double switch_radius = 0.02;  // m
  SpeedProfile speed;           // shape none: the agents' own speed

  const Vec3& target() const { return waypoints.back(); }
};

// The one-waypoint task: what a point target always was.
inline Task point_task(const Vec3& target) {
  Task task;
  task.waypoints = {target};
  return task;
}

}  // namespace jointly
