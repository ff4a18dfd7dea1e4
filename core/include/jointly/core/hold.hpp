// Keeping a second foot on the floor. The foot's leg (six joints on a humanoid) solves its own
// small closure problem: it predicts its answer to the hips' step to first order, then a Newton
// iteration on the leg's 6 x k Jacobian brings the foot frame back exactly where it stands. It
// uses nothing but the leg's joints, the frame handed down to the hip and the hips' step, so it
// stays local to the leg.
#pragma once

#include <jointly/core/controller.hpp>

namespace jointly {

struct HoldError {
  double position = 0;  // m
  double rotation = 0;  // rad
};

// How far the foot of `hold` is from where it is held, for the current frames.
HoldError hold_error(const Model& model, const Data& data, const FootHold& hold);

struct HoldResult {
  bool converged = false;     // the foot is back in place (to 1e-10 m and rad)
  bool within_range = false;  // every leg joint inside its position limits
  double speed_ratio = 0;     // largest |q - q_before| / (speed limit x period) over the leg

  bool ok() const { return converged && within_range && speed_ratio <= 1 + 1e-9; }
};

// The leg's answer to the hips' step. To first order a step dq_hip of the joints between the root
// and the hip (hold.hips) asks the leg for dq_leg = R dq_hip, R = -J_leg^+ J_hip, where J_hip is how
// the foot would move with the leg rigid. The hips' part of `step` is projected, as little as it
// takes, onto the steps whose dq_leg keeps every leg joint inside its limits and its speed limit
// (the leg's veto); then the leg's part of `step` is set to its predicted dq_leg, where the
// closure starts from. The other agents' steps are left alone. True when the veto changed the step.
bool fit_hip_step(const Model& model, const Data& data, const FootHold& hold, double period,
                  Eigen::VectorXd& step);

// Moves the leg so that the foot is back in place, updating the leg's frames, and says whether
// the leg could do it within its limits from q_before over one `period`.
HoldResult restore_hold(const Model& model, Data& data, const FootHold& hold,
                        const Eigen::VectorXd& q_before, double period);

}  // namespace jointly
