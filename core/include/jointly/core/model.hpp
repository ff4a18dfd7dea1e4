// The kinematic tree (Model) and the per-cycle state (Data), kept apart as in Pinocchio: a Model
// is built once and shared read-only; each episode owns a Data that the algorithms write into.
#pragma once

#include <jointly/core/frame.hpp>

#include <Eigen/Core>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace jointly {

enum class JointType { revolute, prismatic };

struct JointModel {
  std::string name;
  JointType type = JointType::revolute;
  int parent = -1;          // index of the parent joint; -1: the root body
  Frame placement;          // this joint's frame at q = 0, in the parent body frame
  Vec3 axis = Vec3::UnitZ();  // unit axis in the joint frame (= the moved body's frame)
  double lower = 0, upper = 0;  // position limits (rad or m); +-inf for a continuous joint
  double max_speed = 3.0;       // rad/s or m/s
  // rad/s^2 or m/s^2: how fast the agent may speed its joint up (controller.hpp); infinity: at once
  double max_acceleration = std::numeric_limits<double>::infinity();
  int subtree_end = 0;          // joints [i, subtree_end) are joint i and all it carries
  // Derived by finalize_model(), so that a cycle composes transforms with a few multiplications:
  enum class AxisKind : unsigned char { x, y, z, general };
  AxisKind axis_kind = AxisKind::general;  // the axis is +-x, +-y, +-z or anything else
  double axis_sign = 1;                    // -1 for -x, -y, -z
  bool placement_is_translation = false;   // the placement does not rotate
};

// Mass and centre of mass of a rigid body, in the body frame.
struct BodyMass {
  double mass = 0;
  Vec3 com = Vec3::Zero();
};

// A named frame rigidly attached to a body: every URDF link, including those merged through fixed
// joints or re-rooted, is one of these.
struct LinkFrame {
  std::string name;
  int body = -1;   // index of the joint that moves it; -1: the root body
  Frame offset;    // the link frame in the body frame
};

// A point rigidly attached to a body (the hand point, a sole centre...).
struct BodyPoint {
  int body = -1;
  Vec3 point = Vec3::Zero();
};

// Joints are in depth-first order, so each subtree is a contiguous range; joint i moves body i.
struct Model {
  std::string name;
  Frame world_from_root;          // the root body is fixed in the world
  BodyMass root_body;
  std::string root_link;
  std::vector<JointModel> joints;
  std::vector<BodyMass> bodies;   // bodies[i] is moved by joints[i]
  std::vector<LinkFrame> links;

  int size() const { return static_cast<int>(joints.size()); }
  double total_mass() const;
  int joint_index(std::string_view joint_name) const;  // -1 when there is none
  const LinkFrame* find_link(std::string_view link_name) const;
  // Joints on the path from the root body to `body`, root side first.
  std::vector<int> path_from_root(int body) const;
};

// Per-cycle state. Every vector is sized once by make_data(); the sweeps never allocate.
struct Data {
  Eigen::VectorXd q;
  Eigen::VectorXd cos_q, sin_q;        // kept with q so that a cycle needs no trigonometry
  std::vector<Frame> world_from_body;  // 0 T_i, handed down the tree
  // Incremental updates of cos_q and sin_q since each joint's last exact cos and sin (see
  // kIncrementalMoves).
  std::vector<int> incremental_moves;
};

// move_joint and turn_joint rotate the cached cosine and sine by the step instead of calling
// cos and sin; each such update may be off by a few units in the last place, and the error adds
// up. Every kIncrementalMoves updates of a joint its cosine and sine are computed again from q,
// so that they stay within about 1e-13 of cos(q) and sin(q) (tests/trigonometry_test.cpp).
inline constexpr int kIncrementalMoves = 256;

// Checks the depth-first order, the unit axes, and that placements, limits, speeds and masses are
// finite (and masses not negative), and fills subtree_end. Every builder of a Model
// calls it last.
void finalize_model(Model& model);

Data make_data(const Model& model);

// Sets every joint position (and its cached cosine and sine).
void set_configuration(const Model& model, Data& data, const Eigen::VectorXd& q);
// Moves joint i by dq; the cached cosine and sine follow by angle addition.
void move_joint(const Model& model, Data& data, int i, double dq);
// Turns revolute joint i to the angle whose cosine and sine are (c, s), a unit pair, the one
// nearest its current angle: q moves by the angle between the cached pair and (c, s).
void turn_joint(Data& data, int i, double c, double s);

// A joint's axis in the world frame, from the rotation of the body it moves: a signed column for a
// coordinate axis (the same numbers as the product, without it).
inline Vec3 world_axis(const JointModel& joint, const Mat3& rotation) {
  if (joint.axis_kind == JointModel::AxisKind::general) return rotation * joint.axis;
  return joint.axis_sign * rotation.col(static_cast<int>(joint.axis_kind));
}

// World frame of every body from the current q (the forward sweep of the agents, run on its own).
void forward_kinematics(const Model& model, Data& data);
// The same for joints [first, last) only, whose parents' frames are current.
void forward_kinematics(const Model& model, Data& data, int first, int last);
// World frame of a body after forward_kinematics(); -1 is the root body.
const Frame& world_frame(const Model& model, const Data& data, int body);
// World position of a body point after forward_kinematics().
Vec3 world_point(const Model& model, const Data& data, const BodyPoint& p);
// World frame of a named link after forward_kinematics().
Frame link_world_frame(const Model& model, const Data& data, const LinkFrame& link);
// Whole-body centre of mass in the world frame after forward_kinematics().
Vec3 center_of_mass(const Model& model, const Data& data);

}  // namespace jointly
