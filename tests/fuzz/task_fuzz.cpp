// Task files, through load_task() as `jointly reach --task T.json` loads them: an accepted task
// keeps its promises (1 to kMaxTaskWaypoints finite waypoints, a positive switching radius, a
// speed profile within its ranges), and task_json() reads back to the same task.
#include "scenario_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace jointly;
  const std::string path = fuzz::write_file("task.json", data, size);
  Task task;
  if (!fuzz::accepted([&] { task = load_task(path); })) return 0;
  fuzz::require(!task.waypoints.empty() && task.waypoints.size() <= kMaxTaskWaypoints, "a task has 1 to kMaxTaskWaypoints waypoints");
  for (const Vec3& w : task.waypoints) fuzz::require_finite(w, "waypoint");
  fuzz::require(task.switch_radius > 0 && std::isfinite(task.switch_radius), "the switching radius is positive");
  const SpeedProfile& p = task.speed;
  if (p.shape == SpeedProfile::Shape::constant) fuzz::require(p.speed >= kMinSpeed && p.speed <= kMaxSpeed, "the speed is within its range");
  if (p.shape == SpeedProfile::Shape::minimum_jerk)
    fuzz::require(p.duration >= kMinDuration && p.duration <= kMaxDuration, "the duration is within its range");
  Task again;
  fuzz::require(fuzz::accepted([&] { again = read_task(task_json(task), "record"); }), "the task's record reads back");
  fuzz::require(task_json(again) == task_json(task), "the record reads back to the same task");
  return 0;
}
