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

struct HoldResult {
  bool converged = false;     // the foot is back in place (to 1e-10 m and rad)
  bool within_range = false;  // every leg joint inside its position limits
  double speed_ratio = 0;     // largest |q - q_before| / (speed limit x period) over the leg

  bool ok() const { return converged && within_range && speed_ratio <= 1 + 1e-9; }
};

// Fits the hip carriers' part of a step to what the leg can follow. To first order a step dq_hip
// of the joints between the root and the hip (hold.hips) asks the leg for dq_leg = R dq_hip,
// R = -J_leg^+ J_hip, where J_hip is how the foot would move with the leg rigid. The step is
// projected, as little as it takes, onto the steps whose dq_leg keeps every leg joint inside its
// limits and its speed limit; the other agents' steps are left alone.
void fit_hip_step(const Model& model, const Data& data, const FootHold& hold, double period,
                  Eigen::VectorXd& step);

// Moves the leg so that the foot is back in place, updating the leg's frames, and says whether
// the leg could do it within its limits from q_before over one `period`.
HoldResult restore_hold(const Model& model, Data& data, const FootHold& hold,
                        const Eigen::VectorXd& q_before, double period);

}  // namespace jointly
