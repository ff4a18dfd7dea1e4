#include <jointly/robots/urdf.hpp>

#include <jointly/core/error.hpp>
#include <jointly/robots/json_input.hpp>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>

namespace jointly {
namespace {

// urdfdom reports why a file is rejected through console_bridge; keep the last error so that our
// one-line message can say it, instead of letting it print on its own.
class LastErrorHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) last = text;
  }
  std::string last;
};

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

std::string joint_where(const std::string& source, const std::string& joint) {
  return source + ": joint '" + joint + "'";
}

// The numbers of the elements we read, as (element, attribute, how many numbers).
struct NumericAttribute {
  std::string_view element, attribute;
  int count;
};
constexpr NumericAttribute kNumericAttributes[] = {
    {"mass", "value", 1},  {"origin", "xyz", 3},   {"origin", "rpy", 3},   {"axis", "xyz", 3},
    {"inertia", "ixx", 1}, {"inertia", "ixy", 1},  {"inertia", "ixz", 1},  {"inertia", "iyy", 1},
    {"inertia", "iyz", 1}, {"inertia", "izz", 1},  {"limit", "lower", 1},  {"limit", "upper", 1},
    {"limit", "velocity", 1}, {"limit", "effort", 1}, {"sphere", "radius", 1}, {"cylinder", "radius", 1},
    {"cylinder", "length", 1}, {"box", "size", 3}};

// urdfdom reads a number it cannot parse as 0, or drops its element: refuse it instead.
void check_numbers(std::string_view element, std::string_view attribute, const std::string& value, const std::string& where) {
  for (const NumericAttribute& a : kNumericAttributes) {
    if (a.element != element || a.attribute != attribute) continue;
    std::istringstream in(value);
    int count = 0;
    for (std::string token; in >> token; ++count) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end != token.c_str() + token.size() || !std::isfinite(v))
        throw InputError(where + ": <" + std::string(element) + "> " + std::string(attribute) + ": '" + token +
                         "' is not a finite number");
    }
    if (count != a.count)
      throw InputError(where + ": <" + std::string(element) + "> " + std::string(attribute) + ": expected " +
                       std::to_string(a.count) + (a.count == 1 ? " number" : " numbers") + ", got '" + value + "'");
  }
}

// What every URDF must satisfy before urdfdom sees it: a bounded shape, so that its recursive XML
// parser neither overflows nor crawls, and numbers that are numbers. A lexical scan: comments,
// CDATA and declarations are skipped, start and end tags are counted, and the attributes of the
// elements we read are checked.
void check_xml(const std::string& xml, const std::string& source) {
  int depth = 0;
  std::size_t joints = 0;
  std::size_t counted_to = 0;  // newlines before here are counted in `line`
  long line = 1;
  auto skip_past = [&xml](std::size_t from, std::string_view end) {
    const std::size_t at = xml.find(end, from);
    return at == std::string::npos ? xml.size() : at + end.size();
  };
  auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  for (std::size_t i = xml.find('<'); i < xml.size(); i = xml.find('<', i)) {
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skip_past(i, "-->");
      continue;
    }
    if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_past(i, "]]>");
      continue;
    }
    if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      i = skip_past(i, ">");
      continue;
    }
    std::size_t end = i + 1;
    for (char quote = 0; end < xml.size() && (quote || xml[end] != '>'); ++end)
      if (quote ? xml[end] == quote : xml[end] == '"' || xml[end] == '\'') quote = quote ? 0 : xml[end];
    if (end >= xml.size()) return;  // unterminated: the parser says so
    line += std::count(xml.begin() + static_cast<std::ptrdiff_t>(counted_to), xml.begin() + static_cast<std::ptrdiff_t>(i), '\n');
    counted_to = i;
    if (xml[i + 1] == '/') {
      --depth;
      i = end + 1;
      continue;
    }
    std::size_t k = i + 1;
    while (k < end && !is_space(xml[k]) && xml[k] != '/') ++k;
    const std::string element = xml.substr(i + 1, k - i - 1);
    if (depth == 1 && element == "joint" && ++joints > kMaxJoints)
      throw InputError(source + ": more than " + std::to_string(kMaxJoints) + " joints");
    if (xml[end - 1] != '/' && ++depth > kMaxXmlDepth)
      throw InputError(source + ": XML nested deeper than " + std::to_string(kMaxXmlDepth) + " elements");
    // Attributes: name = "value" or name = 'value'.
    while (k < end) {
      while (k < end && (is_space(xml[k]) || xml[k] == '/')) ++k;
      const std::size_t name_start = k;
      while (k < end && xml[k] != '=' && !is_space(xml[k])) ++k;
      const std::string attribute = xml.substr(name_start, k - name_start);
      while (k < end && xml[k] != '"' && xml[k] != '\'') ++k;
      if (k >= end) break;
      const std::size_t value_end = xml.find(xml[k], k + 1);
      if (value_end == std::string::npos || value_end > end) break;
      check_numbers(element, attribute, xml.substr(k + 1, value_end - k - 1), source + " line " + std::to_string(line));
      k = value_end + 1;
    }
    i = end + 1;
  }
}

// Names end up in messages and JSON outputs: they must be text.
void check_name(const std::string& name, const std::string& where) {
  bool control = name.empty();
  for (unsigned char c : name) control = control || c < 0x20 || c == 0x7f;
  try {
    (void)Json(name).dump();
  } catch (const Json::exception&) {
    control = true;
  }
  if (control) throw InputError(where + ": a name must be non-empty UTF-8 text without control characters");
}

void check_within(double v, double low, double high, const std::string& where) {
  if (!(v >= low && v <= high)) throw InputError(where + ": " + number_text(v) + " is not " + range_words(low, high));
}

void check_pose(const urdf::Pose& pose, const std::string& where) {
  for (double v : {pose.position.x, pose.position.y, pose.position.z}) check_within(v, -kMaxLength, kMaxLength, where + " origin xyz");
  const double norm2 = pose.rotation.x * pose.rotation.x + pose.rotation.y * pose.rotation.y +
                       pose.rotation.z * pose.rotation.z + pose.rotation.w * pose.rotation.w;
  if (!(std::abs(norm2 - 1) < 1e-6)) throw InputError(where + " origin rpy: not a finite rotation");
}

void check_link(const urdf::Link& link, const std::string& source) {
  const std::string where = source + ": link '" + link.name + "'";
  check_name(link.name, where);
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  check_within(in.mass, 0, kMaxMass, where + " mass");
  check_pose(in.origin, where + " inertial");
  // Exported URDFs carry principal inertias of -1e-20 (rounding); only a real negative is refused.
  for (double v : {in.ixx, in.iyy, in.izz}) check_within(v, -1e-9, kMaxMass * kMaxLength * kMaxLength, where + " inertia");
  for (double v : {in.ixy, in.ixz, in.iyz})
    check_within(v, -kMaxMass * kMaxLength * kMaxLength, kMaxMass * kMaxLength * kMaxLength, where + " inertia");
}

void check_joint(const urdf::Joint& joint, const std::string& source) {
  const std::string where = joint_where(source, joint.name);
  check_name(joint.name, where);
  check_pose(joint.parent_to_joint_origin_transform, where);
  if (joint.type == urdf::Joint::FIXED) return;
  if (joint.mimic) throw InputError(where + " mimics '" + joint.mimic->joint_name + "': mimic joints are not supported");
  if (joint.type != urdf::Joint::REVOLUTE && joint.type != urdf::Joint::CONTINUOUS && joint.type != urdf::Joint::PRISMATIC)
    throw InputError(where + ": only revolute, continuous, prismatic and fixed joints are supported");
  const Vec3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
  if (!axis.allFinite() || !(axis.norm() > 1e-12)) throw InputError(where + ": axis is zero or not finite");
  if (joint.type != urdf::Joint::CONTINUOUS) {
    if (!joint.limits) throw InputError(where + ": has no <limit>");
    check_within(joint.limits->lower, -kMaxJointRange, kMaxJointRange, where + " lower limit");
    check_within(joint.limits->upper, -kMaxJointRange, kMaxJointRange, where + " upper limit");
    if (joint.limits->lower > joint.limits->upper) throw InputError(where + ": lower limit above upper limit");
  }
  if (joint.limits) check_within(joint.limits->velocity, 0, kMaxJointRange, where + " velocity limit");
}

// One tree: every link hangs from the root through its parent joints (urdfdom accepts a detached
// loop of links, each the parent of the next, besides the tree).
void check_one_tree(const urdf::ModelInterface& urdf, const std::string& source) {
  std::size_t reached = 0;
  std::set<std::string> seen;
  for (std::vector<urdf::LinkConstSharedPtr> stack{urdf.getRoot()}; !stack.empty();) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    if (!link || !seen.insert(link->name).second) continue;
    ++reached;
    for (const auto& child : link->child_links) stack.push_back(child);
  }
  if (reached == urdf.links_.size()) return;
  std::string detached;
  for (const auto& [name, link] : urdf.links_)
    if (!seen.count(name)) detached += (detached.empty() ? "'" : ", '") + name + "'";
  throw InputError(source + ": links " + detached + " do not hang from the root link '" + urdf.getRoot()->name +
                   "': the links must form one tree");
}

void check_urdf(const urdf::ModelInterface& urdf, const std::string& source) {
  check_name(urdf.getName(), source + ": robot name");
  if (urdf.joints_.size() > kMaxJoints) throw InputError(source + ": more than " + std::to_string(kMaxJoints) + " joints");
  double mass = 0;
  for (const auto& [name, link] : urdf.links_) {
    check_link(*link, source);
    if (link->inertial) mass += link->inertial->mass;
  }
  for (const auto& [name, joint] : urdf.joints_) check_joint(*joint, source);
  check_one_tree(urdf, source);
  if (!(mass >= kMinTotalMass))
    throw InputError(source + ": the total mass is " + number_text(mass) + " kg, below " + number_text(kMinTotalMass) +
                     " kg: no centre of mass");
}

// The URDF link graph walked from the new root, depth first, building bodies as it goes. The walk
// keeps its own stack (a long chain must not exhaust the call stack), and visits links in the same
// order as the recursion "a link, then each neighbour's walk" would.
class TreeBuilder {
 public:
  explicit TreeBuilder(const urdf::ModelInterface& urdf) : urdf_(urdf) {}

  Model build(const urdf::LinkConstSharedPtr& root) {
    model_.name = urdf_.getName();
    model_.root_link = root->name;
    std::vector<Step> stack;
    place(root, -1, Frame::Identity(), nullptr, stack);
    while (!stack.empty()) {
      const Step s = stack.back();
      stack.pop_back();
      cross(s, stack);
    }
    model_.root_body = finish(root_moment_);
    for (const Moment& m : moments_) model_.bodies.push_back(finish(m));
    finalize_model(model_);
    return model_;
  }

 private:
  struct Moment {
    double mass = 0;
    Vec3 first = Vec3::Zero();
  };

  // A joint still to cross: from a link on `body` (at `offset` in the body frame) to `next`;
  // `reversed` when going from the URDF child to its parent.
  struct Step {
    const urdf::Joint* joint;
    urdf::LinkConstSharedPtr next;
    int body;
    Frame offset;
    bool reversed;
  };

  static BodyMass finish(const Moment& m) { return {m.mass, m.mass > 0 ? Vec3(m.first / m.mass) : Vec3::Zero()}; }

  // Places `link` on `body` with `offset` (link frame in body frame), and stacks its neighbours
  // (last first, so that the first is walked first).
  void place(const urdf::LinkConstSharedPtr& link, int body, const Frame& offset, const urdf::Joint* came_by,
             std::vector<Step>& stack) {
    model_.links.push_back({link->name, body, offset});
    if (link->inertial) {
      Moment& m = body < 0 ? root_moment_ : moments_[body];
      const double mass = link->inertial->mass;
      m.mass += mass;
      m.first += mass * offset.act(frame_of(link->inertial->origin).translation);
    }
    if (link->parent_joint && link->parent_joint.get() != came_by)
      stack.push_back({link->parent_joint.get(), urdf_.getLink(link->parent_joint->parent_link_name), body, offset, true});
    for (auto joint = link->child_joints.rbegin(); joint != link->child_joints.rend(); ++joint)
      if (joint->get() != came_by) stack.push_back({joint->get(), urdf_.getLink((*joint)->child_link_name), body, offset, false});
  }

  void cross(const Step& s, std::vector<Step>& stack) {
    const urdf::Joint& joint = *s.joint;
    const Frame origin = frame_of(joint.parent_to_joint_origin_transform);
    if (joint.type == urdf::Joint::FIXED) {
      place(s.next, s.body, s.offset * (s.reversed ? origin.inverse() : origin), &joint, stack);
      return;
    }
    JointModel j = moving_joint(joint);
    j.parent = s.body;
    // Forward: child frame = offset * origin * motion(q). Reversed: parent frame =
    // offset * motion(q)^-1 * origin^-1, and motion(q)^-1 is the motion about -axis.
    j.placement = s.reversed ? s.offset : s.offset * origin;
    if (s.reversed) j.axis = -j.axis;
    const int index = model_.size();
    model_.joints.push_back(j);
    moments_.emplace_back();
    place(s.next, index, s.reversed ? origin.inverse() : Frame::Identity(), &joint, stack);
  }

  // A joint that check_urdf() has passed, as the agents see it.
  static JointModel moving_joint(const urdf::Joint& joint) {
    JointModel j;
    j.name = joint.name;
    j.axis = Vec3(joint.axis.x, joint.axis.y, joint.axis.z).normalized();
    j.type = joint.type == urdf::Joint::PRISMATIC ? JointType::prismatic : JointType::revolute;
    const double inf = std::numeric_limits<double>::infinity();
    j.lower = joint.type == urdf::Joint::CONTINUOUS ? -inf : joint.limits->lower;
    j.upper = joint.type == urdf::Joint::CONTINUOUS ? inf : joint.limits->upper;
    if (joint.limits && joint.limits->velocity > 0) j.max_speed = joint.limits->velocity;
    return j;
  }

  const urdf::ModelInterface& urdf_;
  Model model_;
  Moment root_moment_;
  std::vector<Moment> moments_;
};

}  // namespace

Frame frame_of(const urdf::Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return {q.normalized().toRotationMatrix(), Vec3(pose.position.x, pose.position.y, pose.position.z)};
}

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source) {
  check_xml(xml, source);
  static std::mutex parser_mutex;  // console_bridge's handler is global
  std::lock_guard lock(parser_mutex);
  LastErrorHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    handler.last = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    const std::string why = handler.last.empty() ? "not a valid URDF" : one_line(handler.last);
    throw InputError(source + ": " + why);
  }
  try {
    check_urdf(*model, source);
  } catch (const InputError&) {
    // A refused link graph may hold a loop of links owning each other (child_links are owning
    // pointers): cut every link's ties so that the model is freed.
    for (const auto& entry : model->links_) {
      entry.second->child_links.clear();
      entry.second->child_joints.clear();
    }
    throw;
  }
  return model;
}

urdf::ModelInterfaceSharedPtr read_urdf_file(const std::string& path) {
  return parse_urdf(read_input_file(path, kMaxUrdfBytes), path);
}

namespace {

// One <collision> element as a shape in its link's frame; false for a mesh.
bool collision_shape(const urdf::Collision& c, const std::string& where, Shape& shape) {
  const Frame origin = frame_of(c.origin);
  auto length = [&where](double v, const char* what) {
    check_within(v, 0, kMaxLength, where + " collision " + what);
    return v;
  };
  switch (c.geometry->type) {
    case urdf::Geometry::SPHERE:
      shape = sphere(origin.translation, length(static_cast<const urdf::Sphere&>(*c.geometry).radius, "sphere radius"));
      return true;
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*c.geometry);
      const Vec3 half = origin.rotation.col(2) * length(cylinder.length, "cylinder length") / 2;
      shape = capsule(origin.translation - half, origin.translation + half, length(cylinder.radius, "cylinder radius"));
      return true;
    }
    case urdf::Geometry::BOX: {
      const urdf::Vector3& dim = static_cast<const urdf::Box&>(*c.geometry).dim;
      shape = box(origin.translation, origin.rotation,
                  Vec3(length(dim.x, "box size"), length(dim.y, "box size"), length(dim.z, "box size")) / 2);
      return true;
    }
    default: return false;
  }
}

}  // namespace

std::vector<BodyShape> urdf_collision_shapes(const urdf::ModelInterface& urdf, const Model& model,
                                             const std::string& source, std::vector<std::string>& mesh_links) {
  std::vector<BodyShape> shapes;
  for (const LinkFrame& link : model.links) {
    const urdf::LinkConstSharedPtr l = urdf.getLink(link.name);
    if (!l) continue;
    bool mesh = false;
    for (const urdf::CollisionSharedPtr& c : l->collision_array) {
      Shape shape;
      if (!c || !c->geometry) continue;
      if (collision_shape(*c, source + ": link '" + link.name + "'", shape))
        shapes.push_back({link.body, link.name, transformed(link.offset, shape)});
      else
        mesh = true;
    }
    if (mesh) mesh_links.push_back(link.name);
  }
  return shapes;
}

Model model_from_urdf(const urdf::ModelInterface& urdf, const std::string& source, const std::string& root_link) {
  const auto root = root_link.empty() ? urdf.getRoot() : urdf.getLink(root_link);
  if (!root) throw InputError(source + ": no link named '" + root_link + "'");
  return TreeBuilder(urdf).build(root);
}

}  // namespace jointly
