// Hand speed control (paper, section 5.3): every agent's step is multiplied by a speed
// coefficient so that the hand moves at a desired speed.
//
//   central      one K_s for all agents, recomputed every cycle by eq. 6 from the measured hand
//                speed (the paper's law; a common coefficient, so not distributed);
//   distributed  each agent adapts its own K_s,i from what the messages already give it (the
//                hand's position and velocity, propagated like the target, and its own
//                contribution dP/dq_i dq_i); no agent reads another's K_s,i or step.
#pragma once

namespace jointly {

// The desired hand speed over an episode.
struct SpeedProfile {
  enum class Shape {
    none,          // no speed control: K_s = 1
    constant,      // `speed` m/s until the target
    minimum_jerk,  // Flash and Hogan's profile from start to target over `duration` s
  };
  enum class Mode { central, distributed };

  Shape shape = Shape::none;
  Mode mode = Mode::central;
  double speed = 0;     // m/s, for constant
  double duration = 0;  // s, for minimum_jerk
};

}  // namespace jointly
