// A task generalises the point target (paper, sections 5.2 and 5.3): an ordered list of
// waypoints whose last is the target, and how fast the hand should go. The active waypoint is the
// first not yet passed; a waypoint counts as passed once the hand is within `switch_radius` of it,
// except the last, which uses the episode's tolerance. The paper attracts the agents by the active
// waypoint itself; here, once the hand is on the path (past the first waypoint), they are attracted
// by a point `lead` switching radii further along the path than the hand's nearest point on it,
// and never more than that beyond the active waypoint.
#pragma once

#include <jointly/core/collision.hpp>
#include <jointly/core/frame.hpp>
#include <jointly/core/speed.hpp>

#include <cstddef>
#include <vector>

namespace jointly {

struct Task {
  std::vector<Vec3> waypoints;  // never empty; the last is the target
  double switch_radius = 0.02;  // m
  // How far ahead of the hand's nearest point on the path the agents' attractor glides, in
  // switching radii, [0, 1): 0 is the paper's attractor, the active waypoint itself (run_episode).
  double lead = 0.5;
  SpeedProfile speed;           // shape none: the agents' own speed
  std::vector<Shape> obstacles; // world frame: what the robot's bodies must keep clear of

  const Vec3& target() const { return waypoints.back(); }
};

// The one-waypoint task: what a point target always was.
inline Task point_task(const Vec3& target) {
  Task task;
  task.waypoints = {target};
  return task;
}

// Curves sampled into waypoints, as the paper's figure 5 (left) sampled its trajectory. A curve of
// length L is cut into n = ceil(L / spacing) pieces of equal length L / n <= spacing, so it gives
// n + 1 points from its start to its end, both included (n = 0 for L = 0: the one start point).
std::size_t sample_count(double length, double spacing);

// Length of the polyline through `points` in order (0 for fewer than two).
double polyline_length(const std::vector<Vec3>& points);

// The polyline through `points` (at least one) sampled at equal arc length.
std::vector<Vec3> sample_polyline(const std::vector<Vec3>& points, double spacing);

// The circle of `radius` about `centre` in the plane normal to `normal` (not zero), sampled at
// equal angles: it starts at its top (the point furthest along world z; for a horizontal circle,
// the point furthest along world x), turns counter-clockwise seen from the tip of the normal (the
// right-hand rule about it) and closes on its start. Facing the robot (normal along x) it starts
// at the top and goes towards -y, the right arm's side.
std::vector<Vec3> sample_circle(const Vec3& centre, const Vec3& normal, double radius, double spacing);

}  // namespace jointly
