// What one control cycle of the joint agents costs, next to what an independent library (KDL)
// needs for the forward kinematics and centre of mass of the same tree alone.
//
//   BM_AgentCycle/hrp2      control_cycle() on the built-in HRP-2 standing on both feet: sense
//                           (backward sweep, shared state, every agent's gradients) then step
//                           (eq. 4, forward sweep, the left leg's closure).
//   BM_AgentCycle/hrp2_braking
//                           the same cycle with every agent braking for the target
//                           (Controller::brakes_for_target).
//   BM_AgentCycle/hrp2_speed_central, /hrp2_speed_distributed
//                           the same cycle under hand speed control at 0.1 m/s, as run_episode
//                           runs it: sense, adapt_speed (eq. 6, or every agent's own law), step
//                           (which also records every agent's contribution to the hand's motion).
//   BM_AgentCycle/hrp2 and the other HRP-2 cycles run without self-collision avoidance, as
//                           before it existed; /hrp2_self_collision the same cycle with every
//                           self-collision pair of HRP-2, /hrp2_obstacles_8 with 8 obstacles
//                           (spheres, capsules, boxes, a half-space) and no self-collision.
//   BM_ClearanceDistances/hrp2, BM_FclDistance/hrp2
//                           the distance work of one cycle with both (every self pair, every
//                           shape against the 8 obstacles but the half-space, which FCL cannot
//                           measure) on the half-sitting shapes: ours as the cycle does it (the
//                           bounding-sphere cull, then proximity() on the pairs that may be within
//                           the influence distance), FCL's distance() (GJK solver GST_INDEP,
//                           nearest points asked) on every pair.
//   BM_ClearanceDistances/hrp2_every_pair, BM_FclDistance/hrp2_culled
//                           the exact kernels alone on every pair, and FCL behind our cull: the
//                           like-for-like ratios. The counter `exact` is the pairs measured exactly.
//   BM_AgentSense/hrp2      sense() alone, on fixed frames: the backward sweep and the gradients.
//   BM_AgentForward/hrp2    forward_kinematics() alone: the agents' forward sweep.
//   BM_HoldClosure/hrp2     restore_hold() alone: the left leg's closed-form closure (its six
//                           angles, its frames, the foot's error and the leg's limits checked),
//                           the least a cycle that keeps the foot in place must add to the
//                           forward sweep and sensing.
//   BM_KdlTreeFkCom/hrp2    KDL on the KDL tree of the same URDF (tests/support KdlFlatTree):
//                           every segment's frame and the whole-body COM, segments laid out flat
//                           parents first, joint positions by index, nothing allocated.
//   BM_AgentCycle/chain:N   control_cycle() on a synthetic serial chain of N revolute joints
//                           (no balance, no held foot); reported with its O(N) fit.
// The counters give the number of joints (and KDL segments), and the time per joint, so that
// AgentCycle/hrp2 / KdlTreeFkCom/hrp2 can be read off the two time columns.
//
// The cycling benchmarks put the robot back at its start posture every kResetEvery iterations so
// that it keeps moving instead of sitting at the target. The reset (one set_configuration and one
// forward sweep, less than one cycle's work) is done inline, without pausing the timer: pausing
// costs more than the reset itself, and once every 300 cycles it adds well under 1 % to the time.
//
// Run (Release build):
//   build/tests/bench/jointly_bench --benchmark_min_time=0.5
#include "support/kdl_tree.hpp"

#include <jointly/core/controller.hpp>
#include <jointly/core/model.hpp>
#include <jointly/robots/builtin.hpp>
#include <jointly/robots/robot.hpp>
#include <jointly/robots/urdf.hpp>

#include <benchmark/benchmark.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <memory>

#include <string>

namespace jointly {
namespace {

constexpr int kResetEvery = 300;

// Back at q0, and the speed law starts afresh (no hand velocity across the jump).
void reset(const Model& model, CycleState& state, const Eigen::VectorXd& q0) {
  set_configuration(model, state.kinematics, q0);
  forward_kinematics(model, state.kinematics);
  state.agents.shared_before = false;
  state.speed.gain.setOnes();
}

void joint_counters(benchmark::State& state, int joints) {
  state.counters["joints"] = joints;
  // Seconds per joint and cycle.
  state.counters["per_joint"] =
      benchmark::Counter(joints, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Runs control cycles towards `target` from q0, back at q0 every kResetEvery cycles; at a
// constant hand speed when `speed` has a shape.
void run_cycles(benchmark::State& state, const Model& model, const Controller& controller,
                const Eigen::VectorXd& q0, const Vec3& target, const SpeedProfile& speed = {}) {
  CycleState cycle = make_cycle_state(model, q0);
  cycle.speed.active = speed.shape != SpeedProfile::Shape::none;
  cycle.speed.mode = speed.mode;
  cycle.speed.desired = speed.speed;
  int since_reset = 0;
  for (auto _ : state) {
    if (++since_reset == kResetEvery) {
      reset(model, cycle, q0);
      since_reset = 0;
    }
    if (cycle.speed.active) {
      sense(model, controller, target, cycle);
      adapt_speed(controller, cycle);
      step(model, controller, cycle);
    } else {
      control_cycle(model, controller, target, cycle);
    }
    benchmark::DoNotOptimize(cycle.kinematics.q.data());
    benchmark::ClobberMemory();
  }
  joint_counters(state, model.size());
}

const Robot& hrp2() {
  static const Robot robot = load_robot("hrp2");
  return robot;
}

const Vec3 kHrp2Target(0.25, -0.15, 0.05);

// The HRP-2 controller of the benchmarks: without self-collision (the library's default) unless
// asked, and with the paper's support leg, which pulls from the start: the reach every figure in
// docs/performance.md was measured on (the leg's veto in most of its cycles).
Controller hrp2_controller(bool self_collision = false) {
  const Robot& robot = hrp2();
  Controller c = stance_controller(robot, posture(robot, robot.start_posture), robot.default_gains);
  c.clearance.self_collision = self_collision;
  c.carriers_wait_for_stall = false;
  return c;
}

// `brakes`: Controller::brakes_for_target.
void BM_AgentCycleHrp2(benchmark::State& state, Vec3 target, bool brakes) {
  const Robot& robot = hrp2();
  const Eigen::VectorXd& q0 = posture(robot, robot.start_posture);
  Controller controller = hrp2_controller();
  controller.brakes_for_target = brakes;
  run_cycles(state, robot.model, controller, q0, target);
}
// The paper's floor target: the legs bend, and the left leg often vetoes part of a step.
BENCHMARK_CAPTURE(BM_AgentCycleHrp2, floor, kHrp2Target, false)->Name("BM_AgentCycle/hrp2");
// The same with every agent braking for the target.
BENCHMARK_CAPTURE(BM_AgentCycleHrp2, braking, kHrp2Target, true)->Name("BM_AgentCycle/hrp2_braking");
// A target at chest height: the same agents, the left leg's closure has less to veto.
BENCHMARK_CAPTURE(BM_AgentCycleHrp2, chest, Vec3(0.3, -0.3, 0.8), false)->Name("BM_AgentCycle/hrp2_chest_target");

void BM_AgentCycleHrp2SelfCollision(benchmark::State& state) {
  const Robot& robot = hrp2();
  run_cycles(state, robot.model, hrp2_controller(true), posture(robot, robot.start_posture), kHrp2Target);
}
BENCHMARK(BM_AgentCycleHrp2SelfCollision)->Name("BM_AgentCycle/hrp2_self_collision");

// Eight obstacles around the right arm's way down to the floor target, none touching at the start.
std::vector<Shape> eight_obstacles() {
  return {sphere({0.35, -0.45, 0.5}, 0.05),   sphere({0.45, -0.1, 0.9}, 0.08),
          sphere({0.2, 0.3, 0.4}, 0.06),      capsule({0.5, -0.6, 0.3}, {0.5, 0.2, 0.3}, 0.03),
          capsule({0.4, -0.5, 1.2}, {0.4, -0.5, 0.6}, 0.02), box({0.55, -0.2, 0.6}, Mat3::Identity(), {0.05, 0.2, 0.02}),
          box({0.4, 0.25, 0.1}, Mat3::Identity(), {0.05, 0.05, 0.1}), half_space({0.7, 0, 0}, {-1, 0, 0})};
}

void BM_AgentCycleHrp2Obstacles(benchmark::State& state) {
  const Robot& robot = hrp2();
  const Eigen::VectorXd& q0 = posture(robot, robot.start_posture);
  const Controller controller = hrp2_controller();
  CycleState cycle = make_cycle_state(robot.model, q0);
  cycle.clearance.obstacles = eight_obstacles();
  int since_reset = 0;
  for (auto _ : state) {
    if (++since_reset == kResetEvery) {
      reset(robot.model, cycle, q0);
      since_reset = 0;
    }
    control_cycle(robot.model, controller, kHrp2Target, cycle);
    benchmark::DoNotOptimize(cycle.kinematics.q.data());
    benchmark::ClobberMemory();
  }
  joint_counters(state, robot.model.size());
}
BENCHMARK(BM_AgentCycleHrp2Obstacles)->Name("BM_AgentCycle/hrp2_obstacles_8");

// The shapes and pairs of one cycle's distance work: every self pair, every shape against every
// obstacle but the half-space (which FCL cannot measure); world shapes at half-sitting.
struct DistanceWork {
  std::vector<Shape> shapes;  // the robot's, then the obstacles
  std::vector<std::array<int, 2>> pairs;
};

DistanceWork hrp2_distance_work() {
  const Robot& robot = hrp2();
  Data data = make_data(robot.model);
  set_configuration(robot.model, data, posture(robot, robot.start_posture));
  forward_kinematics(robot.model, data);
  DistanceWork w;
  for (const BodyShape& s : robot.collision.shapes) w.shapes.push_back(transformed(world_frame(robot.model, data, s.body), s.shape));
  const int robot_shapes = static_cast<int>(w.shapes.size());
  w.pairs = robot.collision.self_pairs;
  for (const Shape& o : eight_obstacles())
    if (o.kind != ShapeKind::half_space) {
      w.shapes.push_back(o);
      for (int k = 0; k < robot_shapes; ++k) w.pairs.push_back({k, static_cast<int>(w.shapes.size()) - 1});
    }
  return w;
}

// Every pair's distance with `distance(j, k)`; with `cull`, as the cycle does (clearance.cpp): the
// bounding spheres of every shape, and only the pairs that may be within the influence distance.
template <class Distance>
void run_distances(benchmark::State& state, const DistanceWork& w, bool cull, Distance distance) {
  const double influence = ClearanceOptions{}.influence;
  std::vector<BoundingSphere> bounds(w.shapes.size());
  long measured = 0;
  for (auto _ : state) {
    if (cull)
      for (std::size_t k = 0; k < w.shapes.size(); ++k) bounds[k] = bounding_sphere(w.shapes[k]);
    double smallest = 1e9;
    for (const auto& [j, k] : w.pairs) {
      if (cull && certainly_beyond(bounds[j], bounds[k], influence)) continue;
      smallest = std::min(smallest, distance(j, k));
      ++measured;
    }
    benchmark::DoNotOptimize(smallest);
  }
  state.counters["pairs"] = static_cast<double>(w.pairs.size());
  state.counters["exact"] = static_cast<double>(measured) / static_cast<double>(state.iterations());
}

void BM_ClearanceDistances(benchmark::State& state, bool cull) {
  const DistanceWork w = hrp2_distance_work();
  run_distances(state, w, cull, [&w](int j, int k) { return proximity(w.shapes[j], w.shapes[k]).distance; });
}
BENCHMARK_CAPTURE(BM_ClearanceDistances, culled, true)->Name("BM_ClearanceDistances/hrp2");
BENCHMARK_CAPTURE(BM_ClearanceDistances, every_pair, false)->Name("BM_ClearanceDistances/hrp2_every_pair");

struct FclObject {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::Transform3d pose = fcl::Transform3d::Identity();
};

FclObject fcl_object(const Shape& s) {
  FclObject f;
  if (s.kind == ShapeKind::sphere) {
    f.geometry = std::make_shared<fcl::Sphered>(s.radius);
    f.pose.translation() = s.a;
  } else if (s.kind == ShapeKind::capsule) {
    f.geometry = std::make_shared<fcl::Capsuled>(s.radius, (s.b - s.a).norm());
    f.pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), s.b - s.a).toRotationMatrix();
    f.pose.translation() = (s.a + s.b) / 2;
  } else {
    f.geometry = std::make_shared<fcl::Boxd>(2 * s.half_size);
    f.pose.linear() = s.axes;
    f.pose.translation() = s.a;
  }
  return f;
}

// FCL's distance() (GJK solver GST_INDEP, nearest points asked) on the same pairs; with `cull`,
// behind the same bounding-sphere cull as ours, for a side-by-side of the exact work alone.
void BM_FclDistance(benchmark::State& state, bool cull) {
  const DistanceWork w = hrp2_distance_work();
  std::vector<FclObject> objects;
  for (const Shape& s : w.shapes) objects.push_back(fcl_object(s));
  fcl::DistanceRequestd request(true);
  request.gjk_solver_type = fcl::GST_INDEP;
  run_distances(state, w, cull, [&objects, &request](int j, int k) {
    fcl::DistanceResultd result;
    fcl::distance(objects[j].geometry.get(), objects[j].pose, objects[k].geometry.get(), objects[k].pose, request, result);
    return result.min_distance;
  });
}
BENCHMARK_CAPTURE(BM_FclDistance, every_pair, false)->Name("BM_FclDistance/hrp2");
BENCHMARK_CAPTURE(BM_FclDistance, culled, true)->Name("BM_FclDistance/hrp2_culled");

void BM_AgentCycleHrp2Speed(benchmark::State& state, SpeedProfile::Mode mode) {
  const Robot& robot = hrp2();
  const Eigen::VectorXd& q0 = posture(robot, robot.start_posture);
  const Controller controller = hrp2_controller();
  SpeedProfile speed;
  speed.shape = SpeedProfile::Shape::constant;
  speed.mode = mode;
  speed.speed = 0.1;
  run_cycles(state, robot.model, controller, q0, kHrp2Target, speed);
}
// Towards the floor target, like BM_AgentCycle/hrp2, so that the two read side by side.
BENCHMARK_CAPTURE(BM_AgentCycleHrp2Speed, central, SpeedProfile::Mode::central)->Name("BM_AgentCycle/hrp2_speed_central");
BENCHMARK_CAPTURE(BM_AgentCycleHrp2Speed, distributed, SpeedProfile::Mode::distributed)
    ->Name("BM_AgentCycle/hrp2_speed_distributed");

// adapt_speed() alone, on the state of a cycle 50 cycles into the episode: the speed law's own
// cost, apart from how the slower motion changes the rest of the cycle. The gains are put back
// every time so that the law keeps working on the same numbers.
void BM_AdaptSpeedHrp2(benchmark::State& state, SpeedProfile::Mode mode) {
  const Robot& robot = hrp2();
  const Eigen::VectorXd& q0 = posture(robot, robot.start_posture);
  const Controller controller = hrp2_controller();
  CycleState cycle = make_cycle_state(robot.model, q0);
  cycle.speed.active = true;
  cycle.speed.mode = mode;
  cycle.speed.desired = 0.1;
  for (int k = 0; k < 50; ++k) {
    sense(robot.model, controller, kHrp2Target, cycle);
    adapt_speed(controller, cycle);
    step(robot.model, controller, cycle);
  }
  sense(robot.model, controller, kHrp2Target, cycle);
  const Eigen::VectorXd gains = cycle.speed.gain;
  for (auto _ : state) {
    cycle.speed.gain = gains;
    adapt_speed(controller, cycle);
    benchmark::DoNotOptimize(cycle.speed.gain.data());
    benchmark::ClobberMemory();
  }
  joint_counters(state, robot.model.size());
}
BENCHMARK_CAPTURE(BM_AdaptSpeedHrp2, central, SpeedProfile::Mode::central)->Name("BM_AdaptSpeed/hrp2_central");
BENCHMARK_CAPTURE(BM_AdaptSpeedHrp2, distributed, SpeedProfile::Mode::distributed)->Name("BM_AdaptSpeed/hrp2_distributed");

void BM_AgentSenseHrp2(benchmark::State& state) {
  const Robot& robot = hrp2();
  const Eigen::VectorXd& q0 = posture(robot, robot.start_posture);
  const Controller controller = hrp2_controller();
  CycleState cycle = make_cycle_state(robot.model, q0);
  for (auto _ : state) {
    sense(robot.model, controller, kHrp2Target, cycle);
    benchmark::DoNotOptimize(cycle.agents.grad_target.data());
    benchmark::DoNotOptimize(cycle.agents.grad_com.data());
    benchmark::ClobberMemory();
  }
  joint_counters(state, robot.model.size());
}
BENCHMARK(BM_AgentSenseHrp2)->Name("BM_AgentSense/hrp2");

void BM_AgentForwardHrp2(benchmark::State& state) {
  const Robot& robot = hrp2();
  const Eigen::VectorXd& q0 = posture(robot, robot.start_posture);
  Data data = make_data(robot.model);
  set_configuration(robot.model, data, q0);
  for (auto _ : state) {
    forward_kinematics(robot.model, data);
    benchmark::DoNotOptimize(data.world_from_body.data());
    benchmark::ClobberMemory();
  }
  joint_counters(state, robot.model.size());
}
BENCHMARK(BM_AgentForwardHrp2)->Name("BM_AgentForward/hrp2");

void BM_HoldClosureHrp2(benchmark::State& state) {
  const Robot& robot = hrp2();
  const Eigen::VectorXd& q0 = posture(robot, robot.start_posture);
  const Controller controller = hrp2_controller();
  const HoldModel& hold = controller.holds.feet.front();
  Data data = make_data(robot.model);
  set_configuration(robot.model, data, q0);
  forward_kinematics(robot.model, data);
  if (!hold.closed_form.applies) {
    state.SkipWithError("HRP-2's left leg should close in closed form");
    return;
  }
  const HoldError before = hold_error(robot.model, data, hold);
  // The right leg's hip moves under the left leg by a cycle's step, which the first closure takes
  // back. The closed form works out all six angles whatever the foot's error, so every later
  // iteration costs the same.
  for (int j : hold.hips) move_joint(robot.model, data, j, 1e-3);
  forward_kinematics(robot.model, data);
  for (auto _ : state) {
    const HoldResult r = restore_hold(robot.model, data, hold, before, controller.locked, q0, controller.period);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(data.q.data());
    benchmark::ClobberMemory();
  }
  joint_counters(state, static_cast<int>(hold.leg.size()));
}
BENCHMARK(BM_HoldClosureHrp2)->Name("BM_HoldClosure/hrp2");

void BM_KdlTreeFkComHrp2(benchmark::State& state) {
  const Robot& robot = hrp2();
  const auto urdf = parse_urdf(std::string(builtin_hrp2_urdf()), "hrp2");
  const KDL::Tree tree = testing::kdl_tree(*urdf);
  const Eigen::VectorXd& q0 = posture(robot, robot.start_posture);
  const testing::KdlFlatTree flat(tree);
  std::vector<double> q;
  for (const std::string& name : flat.joint_names()) q.push_back(q0[robot.model.joint_index(name)]);
  std::vector<KDL::Frame> frames(flat.segment_names().size());
  KDL::Vector com;
  for (auto _ : state) {
    for (double& value : q) value += 1e-6;  // a new configuration every time
    flat.compute(q, frames, com);
    benchmark::DoNotOptimize(com.data);
    benchmark::DoNotOptimize(frames.data());
    benchmark::ClobberMemory();
  }
  joint_counters(state, robot.model.size());
  state.counters["segments"] = static_cast<double>(tree.getNrOfSegments());
}
BENCHMARK(BM_KdlTreeFkComHrp2)->Name("BM_KdlTreeFkCom/hrp2");

// A serial chain of n revolute joints about z, y, x in turn, 0.1 m apart, 1 kg per body.
Model serial_chain(int n) {
  Model model;
  model.name = "chain_" + std::to_string(n);
  model.root_link = "base";
  model.links.push_back({"base", -1, Frame::Identity()});
  const Vec3 axes[3] = {Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitX()};
  for (int i = 0; i < n; ++i) {
    JointModel j;
    j.name = "joint" + std::to_string(i);
    j.type = JointType::revolute;
    j.parent = i - 1;
    j.placement = Frame::Translation(Vec3(0, 0, 0.1));
    j.axis = axes[i % 3];
    j.lower = -3;
    j.upper = 3;
    model.joints.push_back(j);
    model.bodies.push_back({1.0, Vec3(0, 0, 0.05)});
    model.links.push_back({"link" + std::to_string(i), i, Frame::Identity()});
  }
  finalize_model(model);
  return model;
}

void BM_AgentCycleChain(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Model model = serial_chain(n);
  const BodyPoint hand{n - 1, Vec3(0, 0, 0.1)};
  const Controller controller = make_controller(model, hand, {}, {}, uniform_gains(model, 0.01, 0));
  // Off the chain's straight line, well within its reach (0.1 (n + 1) m above the base).
  const double reach = 0.1 * n;
  const Vec3 target = Vec3(0.3 * reach, 0.2 * reach, 0.1 + 0.5 * reach);
  run_cycles(state, model, controller, Eigen::VectorXd::Zero(n), target);
  state.SetComplexityN(n);
}
BENCHMARK(BM_AgentCycleChain)->Name("BM_AgentCycle")->ArgName("chain")->Arg(8)->Arg(32)->Arg(128)
    ->Complexity(benchmark::oN);

}  // namespace
}  // namespace jointly

BENCHMARK_MAIN();
