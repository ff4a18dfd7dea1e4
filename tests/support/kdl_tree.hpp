// KDL as an independent oracle: a KDL tree built from the same urdfdom model, its whole-tree
// forward kinematics and centre of mass. Test and benchmark code only.
#pragma once

#include <kdl/tree.hpp>

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>
#include <urdf_model/model.h>

namespace jointly::testing {

KDL::Tree kdl_tree(const urdf::ModelInterface& urdf);

// Frames of every URDF link in the URDF root frame, and the whole-body COM, for joint
// positions given by joint name (missing joints at 0).
struct KdlPose {
  std::map<std::string, KDL::Frame> frames;
  KDL::Vector com;
  double mass = 0;
};
KdlPose kdl_fk_com(const KDL::Tree& tree, const std::map<std::string, double>& q);

// The same computation laid out flat, parents first, with joint positions by index: what a user
// of KDL would write for speed (no lookups by name in the loop). kdl_fk_com() runs on it.
class KdlFlatTree {
 public:
  explicit KdlFlatTree(const KDL::Tree& tree);
  // Joint names in the order compute() takes their positions.
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  // Every segment's frame (in the order of segment_names()) and the whole-body COM.
  void compute(const std::vector<double>& q, std::vector<KDL::Frame>& frames, KDL::Vector& com) const;
  const std::vector<std::string>& segment_names() const { return segment_names_; }
  double mass() const { return mass_; }

 private:
  struct Entry {
    const KDL::Segment* segment;
    int parent;  // index into the entries; -1: the tree's root
    int joint;   // index into q; -1: a fixed joint
  };
  std::vector<Entry> entries_;
  std::vector<std::string> joint_names_, segment_names_;
  double mass_ = 0;
};

}  // namespace jointly::testing
