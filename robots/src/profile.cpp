#include <jointly/robots/robot.hpp>

#include <jointly/core/error.hpp>
#include <jointly/robots/builtin.hpp>
#include <jointly/robots/shape_json.hpp>
#include <jointly/robots/urdf.hpp>

#include <algorithm>
#include <cmath>
#include <array>
#include <filesystem>

namespace jointly {
namespace {

// Gains used when neither the profile nor the user gives any.
constexpr double kDefaultAlphaTarget = 0.01;
constexpr double kDefaultAlphaCom = 0.01;

struct ProfileSource {
  Json json = Json::object();
  std::string where;  // file name, for messages
  std::filesystem::path dir;
};

Eigen::VectorXd zero_posture(const Model& model) {
  Eigen::VectorXd q(model.size());
  for (int i = 0; i < model.size(); ++i) q[i] = std::clamp(0.0, model.joints[i].lower, model.joints[i].upper);
  return q;
}

std::vector<Sole> read_soles(const ProfileSource& p) {
  std::vector<Sole> soles;
  const auto it = p.json.find("soles");
  if (it == p.json.end()) return soles;
  const std::string where = key_path(p.where, "soles");
  if (array(*it, where, "soles").size() > kMaxSoles)
    throw InputError(where + ": at most " + std::to_string(kMaxSoles) + " soles, got " + std::to_string(it->size()));
  for (std::size_t k = 0; k < it->size(); ++k) {
    const std::string at = key_path(where, "[" + std::to_string(k) + "]");
    const Json& s = (*it)[k];
    require_object(s, at, {"link", "origin", "x", "y"});
    Sole sole;
    sole.link = text(required(s, "link", at), key_path(at, "link"));
    if (s.contains("origin")) sole.origin = vec3(s["origin"], key_path(at, "origin"));
    sole.x_range = interval(required(s, "x", at), key_path(at, "x"));
    sole.y_range = interval(required(s, "y", at), key_path(at, "y"));
    soles.push_back(sole);
  }
  return soles;
}

const LinkFrame& named_link(const Robot& robot, const std::string& name, const std::string& where) {
  const LinkFrame* link = robot.model.find_link(name);
  if (!link) throw InputError(where + ": no link named '" + name + "' in the robot");
  return *link;
}

// The link at the end of the longest chain: a sensible hand when nobody names one.
BodyPoint deepest_link(const Robot& robot, std::string& name) {
  std::size_t best = 0;
  BodyPoint hand;
  name = robot.model.root_link;
  for (const LinkFrame& l : robot.model.links) {
    const std::size_t depth = l.body < 0 ? 0 : robot.model.path_from_root(l.body).size();
    if (depth >= best) {  // on the deepest body, the last link: the end of the chain
      best = depth;
      hand = {l.body, l.offset.translation};
      name = l.name;
    }
  }
  return hand;
}

void read_hand(const ProfileSource& p, Robot& robot) {
  const auto it = p.json.find("hand");
  if (it == p.json.end()) {
    robot.hand = deepest_link(robot, robot.hand_link);
    return;
  }
  const std::string where = key_path(p.where, "hand");
  require_object(*it, where, {"link", "point"});
  robot.hand_link = text(required(*it, "link", where), key_path(where, "link"));
  const Vec3 point = it->contains("point") ? vec3((*it)["point"], key_path(where, "point")) : Vec3::Zero();
  const LinkFrame& link = named_link(robot, robot.hand_link, key_path(where, "link"));
  robot.hand = {link.body, link.offset.act(point)};
}

void read_postures(const ProfileSource& p, Robot& robot) {
  robot.postures["zero"] = zero_posture(robot.model);
  const auto it = p.json.find("postures");
  if (it != p.json.end()) {
    const std::string where = key_path(p.where, "postures");
    if (!it->is_object()) throw InputError(where + ": expected {name: {joint: value}}");
    for (const auto& [name, values] : it->items()) {
      const std::string at = key_path(where, name);
      robot.postures[name] = with_joint_values(robot, zero_posture(robot.model), values, at);
    }
  }
  if (p.json.contains("start_posture")) {
    const std::string where = key_path(p.where, "start_posture");
    robot.start_posture = text(p.json["start_posture"], where);
    if (!robot.postures.count(robot.start_posture))
      throw InputError(where + ": no posture named '" + robot.start_posture + "'");
  }
}

void read_default_gains(const ProfileSource& p, Robot& robot) {
  double alpha_target = kDefaultAlphaTarget, alpha_com = kDefaultAlphaCom;
  const auto it = p.json.find("default_gains");
  if (it == p.json.end()) {
    robot.default_gains = uniform_gains(robot.model, alpha_target, alpha_com);
    return;
  }
  const std::string where = key_path(p.where, "default_gains");
  require_object(*it, where, {"alpha_target", "alpha_com", "joints"});
  if (it->contains("alpha_target")) alpha_target = gain((*it)["alpha_target"], key_path(where, "alpha_target"));
  if (it->contains("alpha_com")) alpha_com = gain((*it)["alpha_com"], key_path(where, "alpha_com"));
  robot.default_gains = uniform_gains(robot.model, alpha_target, alpha_com);
  if (it->contains("joints"))
    robot.default_gains = with_joint_gains(robot, robot.default_gains, (*it)["joints"], key_path(where, "joints"));
}

void read_stall_detours(const ProfileSource& p, Robot& robot) {
  const auto it = p.json.find("stall_detours");
  if (it == p.json.end()) return;
  const std::string where = key_path(p.where, "stall_detours");
  if (array(*it, where, "stall_detours").size() > kMaxStallDetours)
    throw InputError(where + ": at most " + std::to_string(kMaxStallDetours) + " detours, got " + std::to_string(it->size()));
  for (std::size_t k = 0; k < it->size(); ++k)
    robot.stall_detours.push_back(vec3((*it)[k], key_path(where, "[" + std::to_string(k) + "]")));
}

// One acceleration limit for every joint; without the key, the joints speed up at once.
void read_max_acceleration(const ProfileSource& p, Robot& robot) {
  const auto it = p.json.find("max_acceleration");
  if (it == p.json.end()) return;
  const double limit = number_within(*it, key_path(p.where, "max_acceleration"), kMinAcceleration, kMaxAcceleration);
  for (JointModel& joint : robot.model.joints) joint.max_acceleration = limit;
}

// Floor z = 0 at the root sole, axes of the root sole, origin midway between the sole centres.
void place_world(const ProfileSource& p, Robot& robot) {
  if (robot.soles.empty()) return;
  std::string name = "zero";
  if (p.json.contains("world_posture")) name = text(p.json["world_posture"], key_path(p.where, "world_posture"));
  if (!robot.postures.count(name))
    throw InputError(key_path(p.where, "world_posture") + ": no posture named '" + name + "'");
  Data data = make_data(robot.model);
  set_configuration(robot.model, data, robot.postures[name]);
  forward_kinematics(robot.model, data);
  Vec3 mid = Vec3::Zero();
  for (const Sole& s : robot.soles) mid += sole_frame(robot, data, s).translation;
  mid /= static_cast<double>(robot.soles.size());
  const Frame root_sole = sole_frame(robot, data, robot.soles.front());
  mid.z() = root_sole.translation.z();  // the floor is the root sole's plane
  robot.model.world_from_root = Frame{root_sole.rotation, mid}.inverse();
}

// The profile's shapes, over the URDF's primitive shapes of the links they do not name.
std::vector<BodyShape> body_shapes(const ProfileSource& p, const urdf::ModelInterface& urdf, const std::string& source,
                                   Robot& robot) {
  std::vector<std::string> mesh_links;
  std::vector<BodyShape> shapes = urdf_collision_shapes(urdf, robot.model, source, mesh_links);
  const auto it = p.json.find("collision");
  std::vector<BodyShape> given;
  if (it != p.json.end() && it->contains("shapes")) {
    const std::string where = key_path(key_path(p.where, "collision"), "shapes");
    const Json& list = array((*it)["shapes"], where, "shapes");
    if (list.size() > kMaxBodyShapes)
      throw InputError(where + ": at most " + std::to_string(kMaxBodyShapes) + " shapes, got " + std::to_string(list.size()));
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string at = key_path(where, "[" + std::to_string(k) + "]");
      const Shape shape = read_shape(list[k], at, ShapeUse::body);
      const std::string link_name = text(required(list[k], "link", at), key_path(at, "link"));
      const LinkFrame& link = named_link(robot, link_name, key_path(at, "link"));
      given.push_back({link.body, link_name, transformed(link.offset, shape)});
    }
  }
  auto named = [&given](const std::string& link) {
    return std::any_of(given.begin(), given.end(), [&link](const BodyShape& s) { return s.link == link; });
  };
  std::erase_if(shapes, [&named](const BodyShape& s) { return named(s.link); });
  for (const std::string& link : mesh_links)
    if (!named(link))
      robot.warnings.push_back(source + ": link '" + link + "': mesh collision shape skipped (give the link capsules in the profile)");
  shapes.insert(shapes.end(), given.begin(), given.end());
  return shapes;
}

std::vector<std::array<int, 2>> excluded_bodies(const ProfileSource& p, const Robot& robot) {
  std::vector<std::array<int, 2>> excluded;
  const auto it = p.json.find("collision");
  if (it == p.json.end() || !it->contains("exclude")) return excluded;
  const std::string where = key_path(key_path(p.where, "collision"), "exclude");
  const Json& list = array((*it)["exclude"], where, "[link, link] pairs");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string at = key_path(where, "[" + std::to_string(k) + "]");
    const Json& pair = array(list[k], at, "links");
    if (pair.size() != 2) throw InputError(at + ": expected [link, link], got " + shown(pair));
    std::array<int, 2> bodies{};
    for (int j = 0; j < 2; ++j) {
      const std::string name = text(pair[j], key_path(at, "[" + std::to_string(j) + "]"));
      bodies[j] = named_link(robot, name, key_path(at, "[" + std::to_string(j) + "]")).body;
    }
    excluded.push_back(bodies);
  }
  return excluded;
}

// Shapes, floor marks and the self-collision pairs of the start posture.
void read_collision(const ProfileSource& p, const urdf::ModelInterface& urdf, const std::string& source, Robot& robot) {
  if (const auto it = p.json.find("collision"); it != p.json.end())
    require_object(*it, key_path(p.where, "collision"), {"shapes", "exclude"});
  CollisionModel& c = robot.collision;
  c.shapes = body_shapes(p, urdf, source, robot);
  for (BodyShape& s : c.shapes)
    for (const Sole& sole : robot.soles) s.on_floor = s.on_floor || robot.model.find_link(sole.link)->body == s.body;
  Data data = make_data(robot.model);
  set_configuration(robot.model, data, robot.postures.at(robot.start_posture));
  forward_kinematics(robot.model, data);
  c.self_pairs = self_collision_pairs(robot.model, data, c.shapes, excluded_bodies(p, robot));
}

ProfileSource profile_source(const std::string& robot, const std::optional<std::string>& path) {
  ProfileSource p;
  if (path) {
    p.json = read_json_file(*path);
    p.where = *path;
    p.dir = std::filesystem::path(*path).parent_path();
  } else if (robot == "hrp2") {
    p.json = Json::parse(builtin_hrp2_profile());
    p.where = "hrp2 profile";
  } else {
    return p;
  }
  require_object(p.json, p.where,
                 {"name", "urdf", "hand", "soles", "world_posture", "start_posture", "postures", "default_gains", "collision",
                  "stall_detours", "max_acceleration", "support_leg", "turn_demand", "braking"});
  return p;
}

urdf::ModelInterfaceSharedPtr robot_urdf(const std::string& robot, const ProfileSource& p, std::string& source) {
  source = robot;
  if (source.empty()) {
    const auto urdf = p.json.find("urdf");
    source = urdf == p.json.end() ? "hrp2" : (p.dir / text(*urdf, key_path(p.where, "urdf"))).string();
  }
  if (source == "hrp2") {
    source = "hrp2.urdf (built in)";
    return parse_urdf(std::string(builtin_hrp2_urdf()), source);
  }
  return read_urdf_file(source);
}

}  // namespace

Robot load_robot(const std::string& robot_name, const std::optional<std::string>& profile_path) {
  const std::string name = robot_name.empty() && !profile_path ? "hrp2" : robot_name;
  const ProfileSource p = profile_source(name, profile_path);
  std::string source;
  const auto urdf = robot_urdf(name, p, source);
  Robot robot;
  robot.soles = read_soles(p);
  for (const Sole& s : robot.soles)
    if (!urdf->getLink(s.link)) throw InputError(key_path(p.where, "soles") + ": no link named '" + s.link + "' in " + source);
  robot.model = model_from_urdf(*urdf, source, robot.soles.empty() ? "" : robot.soles.front().link);
  if (p.json.contains("name")) robot.model.name = text(p.json["name"], key_path(p.where, "name"));
  read_hand(p, robot);
  read_postures(p, robot);
  read_default_gains(p, robot);
  place_world(p, robot);
  read_collision(p, *urdf, source, robot);
  read_stall_detours(p, robot);
  read_max_acceleration(p, robot);
  if (p.json.contains("support_leg")) robot.carriers_wait_for_stall = support_leg_waits(p.json["support_leg"], key_path(p.where, "support_leg"));
  if (p.json.contains("turn_demand"))
    robot.turn_demand = number_within(p.json["turn_demand"], key_path(p.where, "turn_demand"), 0, kMaxTurnDemand);
  if (p.json.contains("braking")) robot.brakes_for_target = agents_brake(p.json["braking"], key_path(p.where, "braking"));
  return robot;
}

bool support_leg_waits(const Json& value, const std::string& where) { return either(value, where, "on-stall", "always"); }

bool agents_brake(const Json& value, const std::string& where) { return either(value, where, "on", "off"); }

const Eigen::VectorXd& posture(const Robot& robot, const std::string& name, const std::string& where) {
  const auto it = robot.postures.find(name);
  if (it == robot.postures.end()) throw InputError(where + ": no posture named '" + name + "'");
  return it->second;
}

Eigen::VectorXd with_joint_values(const Robot& robot, Eigen::VectorXd q, const Json& values, const std::string& where) {
  if (!values.is_object()) throw InputError(where + ": expected {joint name: value}");
  for (const auto& [name, value] : values.items()) {
    const int i = robot.model.joint_index(name);
    const std::string at = key_path(where, name);
    if (i < 0) throw InputError(at + ": no joint of that name in the robot");
    const JointModel& j = robot.model.joints[i];
    q[i] = finite_number(value, at);
    if (q[i] < j.lower || q[i] > j.upper)
      throw InputError(at + ": " + number_text(q[i]) + " is outside the joint's limits [" + number_text(j.lower) + ", " +
                       number_text(j.upper) + "]");
  }
  return q;
}

std::vector<int> joint_indices(const Robot& robot, const std::vector<std::string>& names, const std::string& where) {
  std::vector<int> indices;
  for (const std::string& name : names) {
    const int i = robot.model.joint_index(name);
    if (i < 0) throw InputError(where + ": no joint named '" + name + "' in the robot");
    indices.push_back(i);
  }
  return indices;
}

}  // namespace jointly
