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

void flatten(const KDL::SegmentMap::const_iterator& element, int parent, std::vector<const KDL::Segment*>& segments,
             std::vector<int>& parents) {
  for (const auto& child : element->second.children) {
    segments.push_back(&child->second.segment);
    parents.push_back(parent);
    flatten(child, static_cast<int>(segments.size()) - 1, segments, parents);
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

KdlFlatTree::KdlFlatTree(const KDL::Tree& tree) {
  std::vector<const KDL::Segment*> segments;
  std::vector<int> parents;
  flatten(tree.getRootSegment(), -1, segments, parents);
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const KDL::Joint& joint = segments[k]->getJoint();
    int index = -1;
    if (joint.getType() != KDL::Joint::None) {
      index = static_cast<int>(joint_names_.size());
      joint_names_.push_back(joint.getName());
    }
    entries_.push_back({segments[k], parents[k], index});
    segment_names_.push_back(segments[k]->getName());
    mass_ += segments[k]->getInertia().getMass();
  }
}

void KdlFlatTree::compute(const std::vector<double>& q, std::vector<KDL::Frame>& frames, KDL::Vector& com) const {
  frames.resize(entries_.size());
  com = KDL::Vector::Zero();
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    const Entry& e = entries_[k];
    const KDL::Frame local = e.segment->pose(e.joint < 0 ? 0.0 : q[e.joint]);
    frames[k] = e.parent < 0 ? local : frames[e.parent] * local;
    com += e.segment->getInertia().getMass() * (frames[k] * e.segment->getInertia().getCOG());
  }
  com = com / mass_;
}

KdlPose kdl_fk_com(const KDL::Tree& tree, const std::map<std::string, double>& q) {
  const KdlFlatTree flat(tree);
  std::vector<double> positions;
  for (const std::string& name : flat.joint_names()) {
    const auto it = q.find(name);
    positions.push_back(it == q.end() ? 0.0 : it->second);
  }
  KdlPose out;
  std::vector<KDL::Frame> frames;
  flat.compute(positions, frames, out.com);
  for (std::size_t k = 0; k < frames.size(); ++k) out.frames[flat.segment_names()[k]] = frames[k];
  out.mass = flat.mass();
  return out;
}

}  // namespace jointly::testing
