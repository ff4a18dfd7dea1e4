// The built-in HRP-2 with either support leg: the profile's, which waits for a stall, or the
// paper's, which pulls on the target from the start (Controller::carriers_wait_for_stall). The
// tests whose episodes or figures were chosen under the paper's law load the latter.
#pragma once

#include <jointly/robots/robot.hpp>

namespace jointly::testing {

inline Robot hrp2_robot(bool support_leg_waits) {
  Robot robot = load_robot("hrp2");
  robot.carriers_wait_for_stall = support_leg_waits;
  return robot;
}

}  // namespace jointly::testing
