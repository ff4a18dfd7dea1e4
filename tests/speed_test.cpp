// Hand speed control (core/speed.hpp): the desired profiles against hand-computed values, HRP-2
// holding constant hand speeds in central and distributed mode, the distributed law's locality,
// its derivative against finite differences and its first-order convergence, and saturation where
// the speed is out of reach.
#include <jointly/core/episode.hpp>
#include <jointly/core/speed.hpp>
#include <jointly/fitness/metrics.hpp>

#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace jointly {
namespace {

using testing::hrp2;
constexpr double kPeriod = 0.005;

SpeedProfile constant_speed(double v, SpeedProfile::Mode mode) {
  SpeedProfile p;
  p.shape = SpeedProfile::Shape::constant;
  p.mode = mode;
  p.speed = v;
  return p;
}

Task speed_task(const Vec3& target, const SpeedProfile& profile) {
  Task t = point_task(target);
  t.speed = profile;
  return t;
}

TEST(DesiredSpeed, MinimumJerkCoversThePathAtRestAtBothEnds) {
  SpeedProfile p;
  p.shape = SpeedProfile::Shape::minimum_jerk;
  p.duration = 2.0;
  const double length = 0.6;
  // Hand-computed: at mid-course tau = 1/2, 30 (1/4 - 1/4 + 1/16) = 1.875.
  EXPECT_NEAR(desired_speed(p, 1.0, length), 1.875 * length / 2.0, 1e-12);
  EXPECT_EQ(desired_speed(p, 0.0, length), 0.0);
  EXPECT_NEAR(desired_speed(p, 2.0, length), 0.0, 1e-12);
  EXPECT_EQ(desired_speed(p, 2.5, length), 0.0);
  // The distance covered is the path's length (Simpson's rule on 2000 intervals: exact for the
  // quartic up to round-off), and the profile is symmetric.
  const int n = 2000;
  double covered = 0;
  for (int k = 0; k <= n; ++k) {
    const double w = k == 0 || k == n ? 1 : k % 2 ? 4 : 2;
    covered += w * desired_speed(p, p.duration * k / n, length);
  }
  EXPECT_NEAR(covered * p.duration / n / 3, length, 1e-12);
  EXPECT_NEAR(desired_speed(p, 0.3, length), desired_speed(p, 1.7, length), 1e-12);
  EXPECT_EQ(desired_speed(constant_speed(0.1, SpeedProfile::Mode::central), 3.0, length), 0.1);
}

// The command is the profile until a minimum-jerk schedule ends; after it, a late hand is told
// to close the rest at to_go / kScheduleCatchUp, at most the schedule's peak speed.
TEST(CommandedSpeed, AfterAMinimumJerkScheduleALateHandClosesTheRest) {
  SpeedProfile p;
  p.shape = SpeedProfile::Shape::minimum_jerk;
  p.duration = 2.0;
  const double length = 0.6;
  EXPECT_EQ(commanded_speed(p, 0.7, length, 0.5), desired_speed(p, 0.7, length));
  EXPECT_NEAR(commanded_speed(p, 2.5, length, 0.03), 0.03 / kScheduleCatchUp, 1e-15);
  EXPECT_NEAR(commanded_speed(p, 2.5, length, 0.4), 1.875 * 0.6 / 2.0, 1e-15);  // the peak
  EXPECT_EQ(commanded_speed(p, 2.5, length, 0.0), 0.0);
  EXPECT_EQ(commanded_speed(constant_speed(0.1, SpeedProfile::Mode::central), 9.0, length, 0.3), 0.1);
}

// The floor target's hand path curves well away from the straight line the schedule is laid
// along, so the hand is late at T; it used to be told to stop there and stalled 0.11 to 0.24 m
// short. Also a target beside the hip, late in distributed mode.
TEST(CommandedSpeed, ALateHandReachesAfterItsMinimumJerkSchedule) {
  struct Case { Vec3 target; double duration; SpeedProfile::Mode mode; };
  for (const Case& c : {Case{{0.25, -0.15, 0.05}, 1.0, SpeedProfile::Mode::central},
                        Case{{0.25, -0.15, 0.05}, 4.0, SpeedProfile::Mode::central},
                        Case{{0.3, -0.45, 0.35}, 1.0, SpeedProfile::Mode::distributed}}) {
    SpeedProfile p;
    p.shape = SpeedProfile::Shape::minimum_jerk;
    p.mode = c.mode;
    p.duration = c.duration;
    const Episode e = hrp2().reach(speed_task(c.target, p));
    EXPECT_EQ(e.outcome, Outcome::reached) << c.target.transpose() << " in " << c.duration << " s";
    EXPECT_GT(e.cycles * kPeriod, c.duration) << "not late: the case tests nothing";
  }
}

// How the measured speed of the cycles from `after` s on compares with a constant desired speed
// v, and the RMS error from kSpeedSettling (each step's measured speed, recorded by the next
// cycle, against the desired speed it was taken for).
struct Tracking {
  int cycles = 0;
  int within_ten_percent = 0;
  double worst_window = 0;  // largest relative error of the mean speed over 4 cycles (20 ms)
  double rms = 0;
};

Tracking tracking(const Episode& e, double v, double after) {
  Tracking t;
  double squares = 0;
  int samples = 0;
  std::vector<double> speeds;
  for (std::size_t c = 1; c < e.trace.size(); ++c) {
    const double step_start = (c - 1) * kPeriod;
    const double measured = e.trace[c].hand_speed;
    if (step_start >= after - 1e-12) speeds.push_back(measured);
    if (step_start >= kSpeedSettling - 1e-12) {
      squares += (measured - e.trace[c - 1].desired_speed) * (measured - e.trace[c - 1].desired_speed);
      ++samples;
    }
  }
  t.cycles = static_cast<int>(speeds.size());
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    t.within_ten_percent += std::abs(speeds[k] - v) <= 0.1 * v;
    if (k + 4 <= speeds.size())
      t.worst_window = std::max(t.worst_window, std::abs((speeds[k] + speeds[k + 1] + speeds[k + 2] + speeds[k + 3]) / 4 - v) / v);
  }
  t.rms = samples ? std::sqrt(squares / samples) : 0;
  return t;
}

// Targets 0.3 to 0.5 m from the start hand (0.08, -0.34, 0.63) over the workspace in front of
// HRP-2. Not the floor target: there the COM rides the edge where the target's share of eq. 4
// changes every cycle and the hand's step alternates by up to a factor 2 from one cycle to the
// next whatever K_s is (the chatter of issue 6, section 2), so no per-cycle speed can be held.
const std::vector<Vec3> kFarTargets = {{0.45, -0.2, 0.7}, {0.3, -0.45, 0.35}, {0.15, -0.45, 1.0}, {0.35, -0.35, 0.55},
                                       {0.4, 0.0, 0.9},   {0.25, 0.1, 0.6},   {0.3, -0.3, 0.8}};

class HandSpeed : public ::testing::TestWithParam<double> {};

// The speed is held within 10 % on 99 % of the cycles after 0.5 s. What is left are single-cycle
// dips (down to -50 %) where a joint reaches a position limit or a held leg vetoes part of the
// hips' step: the step shrinks before any measurement can tell, and the next cycles restore the
// speed. A 20 ms mean strays by at most 15 %, but for one sag of 27 % (distributed, 0.1 m/s,
// towards (0.25, 0.1, 0.6)) near the end, with the held hip roll within its band and its request
// paced by K_s,i (14 % while the request was left out under speed control).
TEST_P(HandSpeed, HeldWithinTenPercentAfterHalfASecondInBothModesDistributedNoWorseThanOneAndAHalfCentral) {
  const double v = GetParam();
  double rms_squares[2] = {0, 0};
  for (auto mode : {SpeedProfile::Mode::central, SpeedProfile::Mode::distributed}) {
    int cycles = 0, within = 0;
    for (const Vec3& target : kFarTargets) {
      const std::string what = std::string(speed_mode_name(mode)) + " towards (" + std::to_string(target.x()) + ", " +
                               std::to_string(target.y()) + ", " + std::to_string(target.z()) + ")";
      const Task task = speed_task(target, constant_speed(v, mode));
      MetricsRecorder recorder(hrp2().robot.model, kPeriod, task);
      const Episode e = hrp2().reach(task, {},
                                     [&recorder](const CycleState& s) { recorder.observe(s); });
      EXPECT_EQ(e.outcome, Outcome::reached) << what;
      const Tracking t = tracking(e, v, 0.5);
      EXPECT_GT(t.cycles, 40) << what << ": the target is too close to test the speed";
      EXPECT_LT(t.worst_window, 0.3) << what;
      EXPECT_EQ(e.speed_saturated_cycles, 0) << what;
      // The metric the fitness uses is this RMS, computed here from the trace.
      EXPECT_NEAR(recorder.metrics().speed_error, t.rms, 1e-12) << what;
      cycles += t.cycles;
      within += t.within_ten_percent;
      rms_squares[static_cast<int>(mode)] += t.rms * t.rms;
    }
    EXPECT_GE(within, 0.99 * cycles) << speed_mode_name(mode) << ": " << cycles - within << " of " << cycles
                                     << " cycles off by more than 10 %";
  }
  const double central = std::sqrt(rms_squares[0] / kFarTargets.size());
  const double distributed = std::sqrt(rms_squares[1] / kFarTargets.size());
  EXPECT_LE(distributed, 1.5 * central) << "distributed " << distributed << " m/s, central " << central << " m/s";
}

INSTANTIATE_TEST_SUITE_P(ConstantSpeeds, HandSpeed, ::testing::Values(0.05, 0.1, 0.2));

TEST(HandSpeedSaturation, ASpeedBeyondTheJointsIsReportedOutOfReach) {
  for (auto mode : {SpeedProfile::Mode::central, SpeedProfile::Mode::distributed}) {
    const Episode e = hrp2().reach(speed_task({0.3, -0.45, 0.35}, constant_speed(20.0, mode)));
    ASSERT_GT(e.cycles, 10);
    // The hand is never as fast as asked, and the episode says so on most cycles.
    for (const CycleRecord& r : e.trace) EXPECT_LT(r.hand_speed, 20.0);
    EXPECT_GT(e.speed_saturated_cycles, e.cycles / 2) << speed_mode_name(mode) << " of " << e.cycles;
    // The joints keep their speed limits (the whole step is at most max_speed x period).
    const Model& model = hrp2().robot.model;
    for (std::size_t c = 1; c < e.trace.size(); ++c)
      for (int i = 0; i < model.size(); ++i)
        ASSERT_LE(std::abs(e.trace[c].q[i] - e.trace[c - 1].q[i]), model.joints[i].max_speed * kPeriod * (1 + 1e-9));
  }
}

// A distributed-mode cycle state some way into an episode, ready for adapt_speed().
struct DistributedState {
  const Robot& robot = hrp2().robot;
  Controller controller = stance_controller(robot, hrp2().q0, robot.default_gains);
  CycleState state = make_cycle_state(robot.model, hrp2().q0);
  Vec3 target{0.45, -0.2, 0.7};

  explicit DistributedState(int cycles, double speed_gain = 1.0) {
    state.speed.active = true;
    state.speed.mode = SpeedProfile::Mode::distributed;
    state.speed.desired = 0.1;
    state.speed.gain.setConstant(speed_gain);
    for (int k = 0; k < cycles; ++k) {
      sense(robot.model, controller, target, state);
      adapt_speed(controller, state);
      step(robot.model, controller, state);
    }
    sense(robot.model, controller, target, state);
  }
};

TEST(DistributedSpeedLaw, AnAgentsUpdateIgnoresEveryOtherAgentsGainStepAndContribution) {
  const DistributedState base(30);
  const int n = base.robot.model.size();
  CycleState reference = base.state;
  adapt_speed(base.controller, reference);
  int moved = 0;
  for (int i = 0; i < n; ++i) {
    CycleState other = base.state;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      other.speed.gain[j] *= 3.7;
      other.speed.contribution[j] = Vec3(0.01 * j, -0.02, 0.003) - 2 * other.speed.contribution[j];
      other.speed.headroom[j] = other.speed.limited(j) ? 5.0 : 1.0;
      other.speed.asked[j] += 0.01;
      other.agents.step[j] += 0.01;
    }
    adapt_speed(base.controller, other);
    EXPECT_EQ(other.speed.gain[i], reference.speed.gain[i]) << base.robot.model.joints[i].name;
    // Not vacuous: its own contribution does change its update.
    CycleState own = base.state;
    own.speed.contribution[i] = 2 * own.speed.contribution[i] + Vec3(0.001, 0.001, 0.001);
    adapt_speed(base.controller, own);
    moved += own.speed.gain[i] != reference.speed.gain[i];
  }
  EXPECT_GT(moved, 10);
}

// |v| after one step from `base` with agent i's K_s,i scaled by exp(h): the next sense measures it.
double hand_speed_after_step(const DistributedState& base, int i, double h) {
  CycleState s = base.state;
  s.speed.gain[i] *= std::exp(h);
  step(base.robot.model, base.controller, s);
  sense(base.robot.model, base.controller, base.target, s);
  return s.agents.shared.hand_velocity.norm();
}

TEST(DistributedSpeedLaw, ShareIsTheDerivativeOfTheHandSpeedInTheLogOfTheAgentsGain) {
  // Small coefficients keep every step far from its speed limit, where |v| is smooth in K_s,i.
  const DistributedState base(30, 0.05);
  CycleState stepped = base.state;
  step(base.robot.model, base.controller, stepped);
  for (int i = 0; i < base.robot.model.size(); ++i) ASSERT_FALSE(stepped.speed.limited(i)) << i;
  sense(base.robot.model, base.controller, base.target, stepped);
  const Vec3 v = stepped.agents.shared.hand_velocity;
  constexpr double h = 1e-5;
  int compared = 0;
  for (int i = 0; i < base.robot.model.size(); ++i) {
    const double share = speed_share(v, stepped.speed.contribution[i], kPeriod);
    const double fd = (hand_speed_after_step(base, i, h) - hand_speed_after_step(base, i, -h)) / (2 * h);
    // First order in the step: the hand's path bends by O(dq^2) within one step.
    EXPECT_NEAR(share, fd, 1e-3 * v.norm()) << base.robot.model.joints[i].name;
    compared += std::abs(fd) > 0.01 * v.norm();
  }
  EXPECT_GT(compared, 8);
}

// The first-order hand speed after every agent has updated its coefficient: each agent's part of
// the speed scales with its own coefficient (speed_share), the shares given as fractions of |v|.
double speed_after_update(const std::vector<double>& fractions, double speed, double desired) {
  Vec3 velocity(speed, 0, 0);
  const SpeedSignal signal = speed_signal(velocity, desired, desired, kPeriod);
  double after = 0;
  for (double w : fractions) {
    const Vec3 contribution(w * speed * kPeriod, 0, 0);  // w = v . c / (|v|^2 dt)
    after += w * speed * agent_speed_gain(1.0, contribution, false, signal);
  }
  return after;
}

// speed.hpp's convergence argument, on shares where the balance part holds the hand back by more
// than the net speed (1.5 of it): the law that left the holding agents alone multiplied the log
// error by 1 - G = -1.5 there (it grew and changed sign); scaling the motion as a whole shrinks
// it, by at least 1 - n kFullShare / 4 with n agents below a full share, whatever their signs.
TEST(DistributedSpeedLaw, TheLogSpeedErrorShrinksHoweverMuchTheHandIsHeldBack) {
  const std::vector<std::vector<double>> cases = {
      {2.0, 0.5, -1.5},                     // every agent at least a full share: deadbeat
      {1.8, 0.6, 0.1, -0.05, -1.45},        // two below a full share, one each way
      {0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1},  // ten equal small shares
      {3.0, -0.08, -0.12, 0.07, -1.87}};
  for (const auto& fractions : cases) {
    double sum = 0;
    int small = 0;
    for (double w : fractions) {
      sum += w;
      small += std::abs(w) < 0.15;
    }
    ASSERT_NEAR(sum, 1.0, 1e-12);
    for (double speed : {0.08, 0.095, 0.105, 0.12}) {
      const double before = std::log(0.1 / speed);
      const double after = std::log(0.1 / speed_after_update(fractions, speed, 0.1));
      // Beyond first order: ln(1 + x) against x, at most 0.2^2 / 2 relative for these errors.
      EXPECT_LE(std::abs(after), (small * 0.15 / 4 + 0.02) * std::abs(before)) << fractions.size() << " agents at " << speed;
    }
  }
}

// The last step went at the speed it was asked for, and the schedule now asks for 1.5 times more
// (a minimum-jerk profile speeding up): no error to share out, so every agent that moves the hand
// takes the whole factor, whatever its share, and the motion keeps its composition; one that does
// not move the hand keeps its coefficient. With a 10 % error on top, the error's part is shared.
TEST(DistributedSpeedLaw, TheSchedulesOwnChangeIsTakenInFullByEveryAgentThatMovesTheHand) {
  const double asked = 0.1, measured = 0.1, now = 0.15;
  const Vec3 velocity(measured, 0, 0);
  const SpeedSignal on_time = speed_signal(velocity, now, asked, kPeriod);
  for (double w : {-0.6, -0.02, 0.01, 0.05, 0.14, 0.3, 1.2}) {
    const Vec3 contribution(w * measured * kPeriod, 0, 0);
    EXPECT_NEAR(agent_speed_gain(0.4, contribution, false, on_time), 0.4 * now / asked, 1e-6) << "share " << w;
  }
  EXPECT_EQ(agent_speed_gain(0.4, Vec3::Zero(), false, on_time), 0.4);
  const SpeedSignal late = speed_signal(Vec3(0.9 * measured, 0, 0), now, asked, kPeriod);
  const auto factor = [&](double w) {
    return agent_speed_gain(1.0, Vec3(w * 0.9 * measured * kPeriod, 0, 0), false, late) / (now / asked);
  };
  EXPECT_NEAR(factor(0.5), 1 / 0.9, 1e-6);           // a full share: the whole correction
  EXPECT_NEAR(factor(0.075), std::pow(1 / 0.9, 0.5), 1e-6);  // half a full share: half of it, in the log
}

}  // namespace
}  // namespace jointly
