#include "support/kdl_tree.hpp"

#include <stdexcept>

namespace jointly::testing {
namespace {

KDL::Vector vector(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

KDL::Frame frame(const urdf::Pose& p) {
  return {KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w), vector(p.position)};
}

KDL::Joint joint_of(const urdf::Joint& j) {
  const KDL::Frame origin = frame(j.parent_to_joint_origin_transform);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(j.name, origin.p, origin.M * vector(j.axis), KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(j.name, origin.p, origin.M * vector(j.axis), KDL::Joint::TransAxis);
    case urdf::Joint::FIXED: return KDL::Joint(j.name, KDL::Joint::None);
    default: throw std::runtime_error("joint type not handled by the KDL oracle: " + j.name);
  }
}

KDL::RigidBodyInertia inertia_of(const urdf::Link& link) {
  if (!link.inertial) return KDL::RigidBodyInertia::Zero();
  const auto& in = *link.inertial;
  // Only mass and COM matter to this oracle; the rotational inertia is left at zero.
  return KDL::RigidBodyInertia(in.mass, frame(in.origin).p, KDL::RotationalInertia::Zero());
}

void add_children(KDL::Tree& tree, const urdf::Link& link) {
  for (const auto& child : link.child_links) {
    const urdf::Joint& j = *child->parent_joint;
    KDL::Segment segment(child->name, joint_of(j), frame(j.parent_to_joint_origin_transform), inertia_of(*child));
    if (!tree.addSegment(segment, link.name)) throw std::runtime_error("KDL refused segment " + child->name);
    add_children(tree, *child);
  }
}

void walk(const KDL::SegmentMap::const_iterator& element, const KDL::Frame& parent,
          const std::map<std::string, double>& q, KdlPose& out) {
  for (const auto& child : element->second.children) {
    const KDL::Segment& segment = child->second.segment;
    const auto it = q.find(segment.getJoint().getName());
    const double value = segment.getJoint().getType() == KDL::Joint::None || it == q.end() ? 0.0 : it->second;
    const KDL::Frame f = parent * segment.pose(value);
    out.frames[segment.getName()] = f;
    const double m = segment.getInertia().getMass();
    out.com += m * (f * segment.getInertia().getCOG());
    out.mass += m;
    walk(child, f, q, out);
  }
}

}  // namespace

KDL::Tree kdl_tree(const urdf::ModelInterface& urdf) {
  // KDL's root segment carries no inertia, so the URDF root hangs below a virtual one.
  const auto root = urdf.getRoot();
  KDL::Tree tree("kdl_virtual_root");
  tree.addSegment(KDL::Segment(root->name, KDL::Joint(KDL::Joint::None), KDL::Frame::Identity(), inertia_of(*root)),
                  "kdl_virtual_root");
  add_children(tree, *root);
  return tree;
}

KdlPose kdl_fk_com(const KDL::Tree& tree, const std::map<std::string, double>& q) {
  KdlPose out;
  out.com = KDL::Vector::Zero();
  walk(tree.getRootSegment(), KDL::Frame::Identity(), q, out);
  out.com = out.com / out.mass;
  return out;
}

}  // namespace jointly::testing
