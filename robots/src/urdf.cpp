#include <jointly/robots/urdf.hpp>

#include <jointly/core/error.hpp>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>

namespace jointly {
namespace {

// urdfdom reports why a file is rejected through console_bridge; keep the last error so that our
// one-line message can say it, instead of letting it print on its own.
class LastErrorHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) last = text;
  }
  std::string last;
};

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

std::string joint_where(const std::string& source, const std::string& joint) {
  return source + ": joint '" + joint + "'";
}

// The URDF link graph walked from the new root, building bodies as it goes.
class TreeBuilder {
 public:
  TreeBuilder(const urdf::ModelInterface& urdf, const std::string& source) : urdf_(urdf), source_(source) {}

  Model build(const urdf::LinkConstSharedPtr& root) {
    model_.name = urdf_.getName();
    model_.root_link = root->name;
    visit(root, -1, Frame::Identity(), nullptr);
    model_.root_body = finish(root_moment_);
    for (const Moment& m : moments_) model_.bodies.push_back(finish(m));
    finalize_model(model_);
    return model_;
  }

 private:
  struct Moment {
    double mass = 0;
    Vec3 first = Vec3::Zero();
  };

  static BodyMass finish(const Moment& m) { return {m.mass, m.mass > 0 ? Vec3(m.first / m.mass) : Vec3::Zero()}; }

  // Places `link` on `body` with `offset` (link frame in body frame), then its neighbours.
  void visit(const urdf::LinkConstSharedPtr& link, int body, const Frame& offset, const urdf::Joint* came_by) {
    model_.links.push_back({link->name, body, offset});
    if (link->inertial) {
      Moment& m = body < 0 ? root_moment_ : moments_[body];
      const double mass = link->inertial->mass;
      m.mass += mass;
      m.first += mass * offset.act(frame_of(link->inertial->origin).translation);
    }
    for (const auto& joint : link->child_joints)
      if (joint.get() != came_by) cross(*joint, urdf_.getLink(joint->child_link_name), body, offset, false);
    if (link->parent_joint && link->parent_joint.get() != came_by)
      cross(*link->parent_joint, urdf_.getLink(link->parent_joint->parent_link_name), body, offset, true);
  }

  // Walks through `joint` to `next`; `reversed` when going from the URDF child to its parent.
  void cross(const urdf::Joint& joint, const urdf::LinkConstSharedPtr& next, int body, const Frame& offset,
             bool reversed) {
    const Frame origin = frame_of(joint.parent_to_joint_origin_transform);
    if (joint.type == urdf::Joint::FIXED) {
      visit(next, body, offset * (reversed ? origin.inverse() : origin), &joint);
      return;
    }
    JointModel j = moving_joint(joint);
    j.parent = body;
    // Forward: child frame = offset * origin * motion(q). Reversed: parent frame =
    // offset * motion(q)^-1 * origin^-1, and motion(q)^-1 is the motion about -axis.
    j.placement = reversed ? offset : offset * origin;
    if (reversed) j.axis = -j.axis;
    const int index = model_.size();
    model_.joints.push_back(j);
    moments_.emplace_back();
    visit(next, index, reversed ? origin.inverse() : Frame::Identity(), &joint);
  }

  JointModel moving_joint(const urdf::Joint& joint) const {
    const std::string where = joint_where(source_, joint.name);
    if (joint.mimic) throw InputError(where + " mimics '" + joint.mimic->joint_name + "': mimic joints are not supported");
    JointModel j;
    j.name = joint.name;
    const Vec3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (!(axis.norm() > 1e-12) || !axis.allFinite()) throw InputError(where + ": axis is zero or not finite");
    j.axis = axis.normalized();
    switch (joint.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: j.type = JointType::revolute; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::prismatic; break;
      default: throw InputError(where + ": only revolute, continuous, prismatic and fixed joints are supported");
    }
    const double inf = std::numeric_limits<double>::infinity();
    j.lower = -inf;
    j.upper = inf;
    if (joint.type != urdf::Joint::CONTINUOUS) {
      if (!joint.limits) throw InputError(where + ": has no <limit>");
      j.lower = joint.limits->lower;
      j.upper = joint.limits->upper;
      if (!(j.lower <= j.upper)) throw InputError(where + ": lower limit above upper limit");
    }
    if (joint.limits && joint.limits->velocity > 0) j.max_speed = joint.limits->velocity;
    return j;
  }

  const urdf::ModelInterface& urdf_;
  const std::string& source_;
  Model model_;
  Moment root_moment_;
  std::vector<Moment> moments_;
};

}  // namespace

Frame frame_of(const urdf::Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return {q.normalized().toRotationMatrix(), Vec3(pose.position.x, pose.position.y, pose.position.z)};
}

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source) {
  static std::mutex parser_mutex;  // console_bridge's handler is global
  std::lock_guard lock(parser_mutex);
  LastErrorHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    handler.last = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    const std::string why = handler.last.empty() ? "not a valid URDF" : one_line(handler.last);
    throw InputError(source + ": " + why);
  }
  return model;
}

urdf::ModelInterfaceSharedPtr read_urdf_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_urdf(text.str(), path);
}

Model model_from_urdf(const urdf::ModelInterface& urdf, const std::string& source, const std::string& root_link) {
  const auto root = root_link.empty() ? urdf.getRoot() : urdf.getLink(root_link);
  if (!root) throw InputError(source + ": no link named '" + root_link + "'");
  return TreeBuilder(urdf, source).build(root);
}

}  // namespace jointly
