// Keeping a second foot on the floor. The foot's leg (six joints on a humanoid) solves its own
// small closure problem: a Newton iteration on the leg's 6 x k Jacobian that brings the foot frame
// back to where it stands. It uses nothing but the leg's joints and the frame handed down to the
// hip, so it stays local to the leg.
#pragma once

#include <jointly/core/controller.hpp>

namespace jointly {

struct HoldError {
  double position = 0;  // m
  double rotation = 0;  // rad
};

// How far the foot of `hold` is from where it is held, for the current frames.
HoldError hold_error(const Model& model, const Data& data, const FootHold& hold);

// Moves the leg so that the foot is back in place, updating the leg's frames. False when that
// needs a joint outside its limits, or faster than its speed limit from q_before over `period`.
bool restore_hold(const Model& model, Data& data, const FootHold& hold,
                  const Eigen::VectorXd& q_before, double period);

}  // namespace jointly
