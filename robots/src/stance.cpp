// The controller of a robot standing in a posture: its support polygon, its held feet, its gains.
#include <jointly/robots/robot.hpp>

#include <algorithm>
#include <stdexcept>

namespace jointly {

Frame sole_frame(const Robot& robot, const Data& data, const Sole& sole) {
  const LinkFrame& link = *robot.model.find_link(sole.link);
  return link_world_frame(robot.model, data, link) * Frame::Translation(sole.origin);
}

Controller stance_controller(const Robot& robot, const Eigen::VectorXd& q0, Gains gains, const std::vector<int>& failed) {
  const Model& model = robot.model;
  Data data = make_data(model);
  set_configuration(model, data, q0);
  forward_kinematics(model, data);
  std::vector<Vec2> corners;
  std::vector<HoldModel> holds;
  for (std::size_t k = 0; k < robot.soles.size(); ++k) {
    const Sole& sole = robot.soles[k];
    const Frame world_sole = sole_frame(robot, data, sole);
    for (double x : {sole.x_range[0], sole.x_range[1]})
      for (double y : {sole.y_range[0], sole.y_range[1]}) corners.push_back(world_sole.act(Vec3(x, y, 0)).head<2>());
    if (k == 0) continue;  // the root foot is the fixed base of the tree
    const LinkFrame& link = *model.find_link(sole.link);
    HoldModel hold = make_hold(model, sole.link, link.body, link.offset * Frame::Translation(sole.origin), world_sole, robot.hand);
    if (!hold.leg.empty()) holds.push_back(std::move(hold));  // a foot on the root body stands on its own
  }
  Controller c = make_controller(model, robot.hand, convex_support(corners), std::move(holds), std::move(gains));
  for (int i : failed) c.locked[i] = 1;
  c.collision = robot.collision;
  c.stall_detours = robot.stall_detours;
  c.carriers_wait_for_stall = robot.carriers_wait_for_stall;
  c.turn_demand = robot.turn_demand;
  c.brakes_for_target = robot.brakes_for_target;
  c.clearance.self_collision = robot.self_collision;
  return c;
}

Controller with_gains(const Controller& stance, Gains gains, const std::vector<int>& failed) {
  const auto n = static_cast<Eigen::Index>(stance.locked.size());
  if (gains.alpha_target.size() != n || gains.alpha_com.size() != n)
    throw std::invalid_argument("gains do not match the stance's joints");
  Controller c = stance;
  c.gains = std::move(gains);
  std::fill(c.locked.begin(), c.locked.end(), 0);
  for (int i : failed) c.locked[i] = 1;
  return c;
}

}  // namespace jointly
