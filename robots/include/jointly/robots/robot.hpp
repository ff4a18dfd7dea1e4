// A robot ready for the agents: its kinematic tree plus what URDF does not say (the profile):
// the hand, the soles, the named postures, the default gains.
//
// Profile (JSON), every key optional except where noted:
//   "name": text
//   "urdf": path of the URDF, relative to the profile (used when no URDF is given)
//   "hand": {"link": name (required), "point": [x, y, z] in the link frame}
//   "soles": [{"link": name, "origin": [x, y, z] sole centre in the link frame,
//              "x": [min, max], "y": [min, max] contact rectangle around it}, ...]
//            the first sole is the root foot: the tree is rooted there, and the other feet are
//            held by their legs. The support polygon is the convex hull of all soles.
//   "world_posture": posture that defines the world frame: floor z = 0 at the root sole, axes of
//            the root sole, origin midway between the sole centres
//   "start_posture": the posture episodes start from ("zero" by default)
//   "postures": {name: {joint: value, ...}}; joints not named are at 0 (clamped into their limits)
//   "default_gains": {"alpha_target": a, "alpha_com": b, "joints": {joint: {"alpha_target": a,
//            "alpha_com": b}}}
//   "collision": {"shapes": [{"link": name, "kind": ..., ...}, ...], "exclude": [[link, link], ...]}
//            the bodies' collision shapes, each in its link's frame (shape_json.hpp), replacing the
//            URDF's <collision> shapes of the links they name; "exclude": body pairs that are never
//            checked against each other (besides adjacent bodies and bodies that touch in the
//            start posture, which never are). Without shapes, the URDF's primitive shapes are used
//            (a mesh is skipped with a warning naming its link).
//   "stall_detours": [[dx, dy, dz], ...] at most 16 offsets (m, world frame) from a target the
//            hand stalls short of: the episode sends the hand there first, one detour per stall
//            (Controller::stall_detours, episode.hpp); none by default
//   "max_acceleration": rad/s^2 (m/s^2 for a prismatic joint), for every joint: how fast an agent
//            may speed its joint up (JointModel::max_acceleration, controller.hpp); URDF has no
//            such limit, so without the key the joints speed up at once
//   "support_leg": "always" | "on-stall": whether the support leg (the joints that carry a held
//            leg's hip) pulls on the target from the start, as in the paper, or keeps the balance
//            only until the hand stalls (Controller::carriers_wait_for_stall); "always" by default
//   "turn_demand": rad, from 0 to 1: how much an agent must be asked to step against its last
//            motion before it turns back (Controller::turn_demand, controller.hpp); 0 turns at
//            once, as in the paper; kTurnDemand by default
//   "braking": "on" | "off": whether the agents brake for the target, no faster on the way to it
//            than they could stop at their acceleration limits (Controller::brakes_for_target,
//            controller.hpp), or speed on until their gradients turn, as in the paper; "off" by
//            default
// Without a profile, or without soles, the URDF root link is the world frame, the hand (unless
// named) is the end of the longest chain, and there is no balance objective: a fixed-base arm.
//
// Ranges (beyond them, an InputError naming the file and the key): points, sole origins and
// rectangles within +-1000 m (kMaxLength); at most 16 soles; max_acceleration from 1e-6 to 1e6;
// posture values within the joint's limits; gains (here and in gains files) from 0 to 1000
// (kMaxGain). The URDF's own limits are in urdf.hpp, those of every JSON file in json_input.hpp.
#pragma once

#include <jointly/core/controller.hpp>
#include <jointly/core/model.hpp>
#include <jointly/robots/json_input.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace jointly {

struct Sole {
  std::string link;
  Vec3 origin = Vec3::Zero();  // centre of the sole, in the link frame
  Vec2 x_range, y_range;       // contact rectangle around the centre
};

struct Robot {
  Model model;
  std::string hand_link;
  BodyPoint hand;
  std::vector<Sole> soles;  // soles.front() is the root foot
  std::map<std::string, Eigen::VectorXd> postures;
  std::string start_posture = "zero";
  Gains default_gains;
  CollisionModel collision;           // shapes and self-collision pairs (clearance.hpp)
  std::vector<Vec3> stall_detours;    // Controller::stall_detours
  bool carriers_wait_for_stall = false;  // Controller::carriers_wait_for_stall
  double turn_demand = kTurnDemand;      // Controller::turn_demand
  bool brakes_for_target = false;        // Controller::brakes_for_target
  // ClearanceOptions::self_collision of the stance's controllers: off unless a command asks for
  // it (reach by default, compare with --self-collision on, evolve and study where the run config
  // says "self_collision": "on").
  bool self_collision = false;
  std::vector<std::string> warnings;  // one line each, for the user (a skipped mesh shape)
};

constexpr std::size_t kMaxSoles = 16;
constexpr double kMaxGain = 1000;
constexpr std::size_t kMaxBodyShapes = 1000;
constexpr std::size_t kMaxStallDetours = 16;
constexpr double kMinAcceleration = 1e-6, kMaxAcceleration = 1e6;
constexpr double kMaxTurnDemand = 1;  // rad

// Profiles (profile.cpp). "hrp2" is the built-in HRP-2; anything else is a URDF file; empty: the
// profile's "urdf" (relative to the profile), else the built-in HRP-2. The profile, when given, is
// a file; without one, "hrp2" comes with its built-in profile.
Robot load_robot(const std::string& robot, const std::optional<std::string>& profile_path = std::nullopt);

// "always" or "on-stall" (a profile's, a run config's "support_leg"): whether the support leg
// waits for a stall; anything else is an InputError naming `where`.
bool support_leg_waits(const Json& value, const std::string& where);
// "on" or "off" (a profile's, a run config's "braking"): whether the agents brake for the target
// (Robot::brakes_for_target); anything else is an InputError naming `where`.
bool agents_brake(const Json& value, const std::string& where);

const Eigen::VectorXd& posture(const Robot& robot, const std::string& name, const std::string& where = "posture");

// Joint values {"joint name": value} over q, each within its joint's limits; `where` names their
// source in messages.
Eigen::VectorXd with_joint_values(const Robot& robot, Eigen::VectorXd q, const Json& values, const std::string& where);

// Gains files (gains_file.cpp). A gain from 0 to kMaxGain.
double gain(const Json& value, const std::string& where);
// {joint: {"alpha_target": a, "alpha_com": b}} over `gains`.
Gains with_joint_gains(const Robot& robot, Gains gains, const Json& joints, const std::string& where);
// Gains from {"gains": {"joint": {"alpha_target": a, "alpha_com": b}}}, over the robot's defaults;
// "FILE#K" reads member K of a Pareto front (FILE's "members" list, front.json of a run with
// several objectives), a K beyond it is an InputError. A file that exists wins: where "g#1" is a
// file, it is read as a gains file of its own.
Gains read_gains(const Robot& robot, const std::string& path);
Json gains_json(const Robot& robot, const Gains& gains);

// Joints named in a list, for failure sets; an unknown name is an InputError.
std::vector<int> joint_indices(const Robot& robot, const std::vector<std::string>& names, const std::string& where);

// Stances (stance.cpp). The world frame of a sole's centre, after forward_kinematics().
Frame sole_frame(const Robot& robot, const Data& data, const Sole& sole);

// The controller of a robot standing at q0: the support polygon of its soles there, its other
// feet held where they are, these gains and failed agents.
Controller stance_controller(const Robot& robot, const Eigen::VectorXd& q0, Gains gains,
                             const std::vector<int>& failed = {});
// The same stance with other gains and failed agents, without its forward kinematics, support
// polygon and holds built again: what an evaluator builds once per scenario, not per episode.
Controller with_gains(const Controller& stance, Gains gains, const std::vector<int>& failed = {});

}  // namespace jointly
