// Rigid transforms kept as a rotation matrix and a translation: cheaper to compose than a 4x4
// homogeneous matrix, and the only operations the agents need.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace jointly {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct Frame {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();

  static Frame Identity() { return {}; }
  static Frame Translation(const Vec3& t) { return {Mat3::Identity(), t}; }

  // The point p (given in this frame's child coordinates) in the parent coordinates.
  Vec3 act(const Vec3& p) const { return rotation * p + translation; }

  Frame operator*(const Frame& child) const {
    return {rotation * child.rotation, rotation * child.translation + translation};
  }

  Frame inverse() const {
    Mat3 rt = rotation.transpose();
    return {rt, -(rt * translation)};
  }
};

// Rotation of angle (cos_q, sin_q) about the unit axis a (Rodrigues' formula).
inline Mat3 axis_rotation(const Vec3& a, double cos_q, double sin_q) {
  Mat3 k;
  k << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return Mat3::Identity() + sin_q * k + (1 - cos_q) * (k * k);
}

}  // namespace jointly
