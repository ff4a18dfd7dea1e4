// One control cycle of the whole agent society: sense (the sweeps of agents.hpp), then step.
#pragma once

#include <jointly/core/agents.hpp>
#include <jointly/core/model.hpp>
#include <jointly/core/support.hpp>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace jointly {

// The two gains of every agent (eq. 4), indexed like the joints.
struct Gains {
  Eigen::VectorXd alpha_target;
  Eigen::VectorXd alpha_com;
};

Gains uniform_gains(const Model& model, double alpha_target, double alpha_com);

// A foot that stands on the floor besides the root foot. The agents of its leg (the joints on the
// way from the rest of the tree to the foot) do not follow the objectives: after the others have
// moved, they move together so that the foot stays where it is (a closure local to the leg; see
// hold.hpp).
struct FootHold {
  std::string link;
  std::vector<int> leg;   // joints from the hip side to the foot
  std::vector<int> hips;  // derived by make_controller(): the joints from the root to the leg
  int body = -1;          // the body the foot belongs to
  Frame sole_offset;      // the held frame, in that body's frame
  Frame world_pose;       // where it is held
};

struct Controller {
  BodyPoint hand;
  SupportPolygon support;       // empty: no balance objective (a fixed-base arm)
  std::vector<FootHold> holds;
  Gains gains;
  std::vector<char> locked;     // failed agents: they never move, and still relay messages
  std::vector<char> held;       // derived: joints that belong to a leg of `holds`
  std::vector<char> carries_hips;  // derived: joints between the root and a held leg
  double period = 0.005;        // s
};

// Fills the derived fields and checks that the sizes agree with the model.
Controller make_controller(const Model& model, BodyPoint hand, SupportPolygon support,
                           std::vector<FootHold> holds, Gains gains, double period = 0.005);

// Everything a cycle reads and writes, allocated once.
struct CycleState {
  Data kinematics;
  AgentData agents;
  Eigen::VectorXd saved_q, saved_cos, saved_sin;
  Eigen::VectorXd wanted_step;  // the agents' step before a leg vetoed part of it
  bool vetoed = false;          // a held leg could not follow the whole of the last step
};

// State at configuration q, with the frames of a forward sweep.
CycleState make_cycle_state(const Model& model, const Eigen::VectorXd& q);

// Gradients of every agent for the current frames (agents_sense with the controller's data).
void sense(const Model& model, const Controller& controller, const Vec3& target, CycleState& state);

// Eq. 4 for every free agent, bounded by its speed and position limits, then the legs' closure.
// If a leg cannot follow (its limits or its speed), the agents that carry its hip fit their steps
// to what it can follow (fit_hip_step), and failing that keep only the steps it follows one by
// one; the others move on. Leaves the frames current.
void step(const Model& model, const Controller& controller, CycleState& state);

// sense() then step().
void control_cycle(const Model& model, const Controller& controller, const Vec3& target, CycleState& state);

}  // namespace jointly
