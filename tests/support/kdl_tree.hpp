// KDL as an independent oracle: a KDL tree built from the same urdfdom model, its whole-tree
// forward kinematics and centre of mass. Test and benchmark code only.
#pragma once

#include <kdl/tree.hpp>

#include <Eigen/Core>
#include <map>
#include <string>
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

}  // namespace jointly::testing
