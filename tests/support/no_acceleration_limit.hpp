// The built-in HRP-2 with its joints free to speed up at once. Tests of one law of the step
// (eq. 4, the speed share) start every trial from rest, where the acceleration limit
// (acceleration_test.cpp) would hold every step to a_max T^2 and hide the law under test.
#pragma once

#include <jointly/robots/robot.hpp>

#include <limits>

namespace jointly::testing {

inline Robot hrp2_without_acceleration_limit() {
  Robot robot = load_robot("hrp2");
  for (JointModel& joint : robot.model.joints) joint.max_acceleration = std::numeric_limits<double>::infinity();
  return robot;
}

}  // namespace jointly::testing
