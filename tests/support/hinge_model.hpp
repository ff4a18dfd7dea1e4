// The smallest robot a test can reason about by hand: one revolute joint at the origin, limits
// +-3 rad, carrying a point mass.
#pragma once

#include <jointly/core/model.hpp>

#include <string>

namespace jointly::testing {

inline Model one_hinge(const std::string& name, const Vec3& axis, double mass, const Vec3& com) {
  Model m;
  m.name = name;
  JointModel j;
  j.name = "hinge";
  j.axis = axis;
  j.lower = -3;
  j.upper = 3;
  m.joints.push_back(j);
  m.bodies.push_back({mass, com});
  finalize_model(m);
  return m;
}

}  // namespace jointly::testing
