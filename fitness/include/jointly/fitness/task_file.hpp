// Tasks in JSON: an element of a scenario's "tasks", or the file `jointly reach --task` reads.
//
//   {"waypoints": [[x, y, z], ...],                       the waypoints in order, the last the target
//    "curve": {"polyline": [[x, y, z], ...], "spacing": m}                      or, instead, a curve
//    "curve": {"circle": {"centre": [x, y, z], "normal": [x, y, z], "radius": m}, "spacing": m},
//    "switch_radius": m,                                                        default 0.02
//    "lead": how far ahead of the hand the attractor glides, in switching radii, default 0.75
//            (core/task.hpp; 0: the paper's attractor, the active waypoint itself)
//    "speed": {"shape": "constant", "speed": m/s, "mode": "central" | "distributed"}
//             {"shape": "minimum_jerk", "duration": s, "mode": ...}   or {"shape": "none"},
//    "obstacles": [shape, ...]}     spheres, capsules, boxes, half-spaces in the world (shape_json.hpp)
//
// Exactly one of waypoints and curve; curves are sampled as core/task.hpp says. Ranges: 1 to
// kMaxTaskWaypoints waypoints or polyline points, and as many samples at most; coordinates within
// +-1000 m (kMaxLength); switch_radius, spacing and radius 1e-9 to 1000 m; lead 0 to 0.99 (below
// one radius, so that a hand closing on the attractor passes the waypoint); a normal at least
// 1e-9 long; speed kMinSpeed to kMaxSpeed (1e-6 to 100 m/s); duration kMinDuration to kMaxDuration
// (1e-3 to 1e4 s); mode default central.
#pragma once

#include <jointly/core/task.hpp>
#include <jointly/robots/json_input.hpp>
#include <jointly/robots/shape_json.hpp>

#include <cstddef>
#include <string>

namespace jointly {

constexpr std::size_t kMaxTaskWaypoints = 10000;
constexpr double kMinTaskLength = 1e-9;    // m: switch radius, spacing, radius, normal
constexpr double kMaxLead = 0.99;          // switching radii
constexpr double kMinSpeed = 1e-6, kMaxSpeed = 100;        // m/s, here and for reach's --speed
constexpr double kMinDuration = 1e-3, kMaxDuration = 1e4;  // s, here and for reach's --duration

Task read_task(const Json& json, const std::string& where);
Task load_task(const std::string& path);
// The task with its waypoints as sampled: reads back to the same task.
Json task_json(const Task& task);
// A task's (or a scenario's) "speed": {"shape": "none" | "constant" | "minimum_jerk",
// "speed": m/s (constant only), "duration": s (minimum_jerk only), "mode": "central" | "distributed"}.
SpeedProfile read_speed_profile(const Json& json, const std::string& where);
Json speed_profile_json(const SpeedProfile& profile);

}  // namespace jointly
