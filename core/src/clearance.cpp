#include <jointly/core/clearance.hpp>

#include <algorithm>

namespace jointly {
namespace {

// The bodies from the root body (-1) to `body`, both included.
std::vector<int> chain_to(const Model& model, int body) {
  std::vector<int> chain = body < 0 ? std::vector<int>{} : model.path_from_root(body);
  chain.insert(chain.begin(), -1);
  return chain;
}

// Adjacent: every body between a and b on the tree's path from one to the other carries no shape
// (a joint of several axes, such as a hip or an ankle, is a chain of bodies without shapes).
bool adjacent(const Model& model, int a, int b, const std::vector<BodyShape>& shapes) {
  const std::vector<int> to_a = chain_to(model, a), to_b = chain_to(model, b);
  std::size_t common = 0;
  while (common < to_a.size() && common < to_b.size() && to_a[common] == to_b[common]) ++common;
  std::vector<int> between;  // below the meeting body on either side, the ends left out
  for (std::size_t k = common; k + 1 < to_a.size(); ++k) between.push_back(to_a[k]);
  for (std::size_t k = common; k + 1 < to_b.size(); ++k) between.push_back(to_b[k]);
  if (const int meeting = to_a[common - 1]; meeting != a && meeting != b) between.push_back(meeting);
  return std::none_of(between.begin(), between.end(), [&shapes](int body) {
    return std::any_of(shapes.begin(), shapes.end(), [body](const BodyShape& s) { return s.body == body; });
  });
}

bool excluded_pair(int a, int b, const std::vector<std::array<int, 2>>& excluded) {
  return std::any_of(excluded.begin(), excluded.end(), [a, b](const std::array<int, 2>& e) {
    return (e[0] == a && e[1] == b) || (e[0] == b && e[1] == a);
  });
}

// A repulsion f at the world point `at` of `body`. The root body's are dropped: no agent moves it.
void repel(ClearanceData& c, int body, const Vec3& at, const Vec3& f) {
  if (body < 0) return;
  c.force[body] += f;
  c.moment[body] += at.cross(f);
}

double repulsion(const ClearanceOptions& o, double distance) { return std::max(0.0, o.influence - distance); }

}  // namespace

std::vector<std::array<int, 2>> self_collision_pairs(const Model& model, const Data& reference,
                                                     const std::vector<BodyShape>& shapes,
                                                     const std::vector<std::array<int, 2>>& excluded) {
  std::vector<std::array<int, 2>> pairs;
  for (int j = 0; j < static_cast<int>(shapes.size()); ++j)
    for (int k = j + 1; k < static_cast<int>(shapes.size()); ++k) {
      const int a = shapes[j].body, b = shapes[k].body;
      if (a == b || adjacent(model, a, b, shapes) || excluded_pair(a, b, excluded)) continue;
      const Shape sa = transformed(world_frame(model, reference, a), shapes[j].shape);
      const Shape sb = transformed(world_frame(model, reference, b), shapes[k].shape);
      if (proximity(sa, sb).distance <= 0) continue;  // they touch in the reference posture: by design
      pairs.push_back({j, k});
    }
  return pairs;
}

ClearanceData make_clearance_data(const Model& model) {
  ClearanceData c;
  c.force.assign(model.size(), Vec3::Zero());
  c.moment.assign(model.size(), Vec3::Zero());
  c.gradient = Eigen::VectorXd::Zero(model.size());
  return c;
}

double clearance_priority(const ClearanceOptions& o, double min_clearance) {
  const double t = std::clamp((o.influence - min_clearance) / (o.influence - o.safe), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

namespace {

// Lowers `smallest` to the lower bound of a culled pair where that is lower; the square root is
// taken only then, not for every culled pair.
void lower_to_bound(double& smallest, const BoundingSphere& first, const BoundingSphere& second) {
  const double reach = smallest + first.radius + second.radius;
  if (reach > 0 && (first.centre - second.centre).squaredNorm() < reach * reach)
    smallest = std::min(smallest, distance_bound(first, second));
}

// Every shape and obstacle in the world, with its bounding sphere; sized on the first cycle (and
// when the obstacles change in number), allocation-free after that.
void place_shapes(const Model& model, const CollisionModel& collision, const Data& data, ClearanceData& c) {
  c.world_shapes.resize(collision.shapes.size());
  c.shape_bounds.resize(collision.shapes.size());
  for (std::size_t k = 0; k < collision.shapes.size(); ++k) {
    c.world_shapes[k] = transformed(world_frame(model, data, collision.shapes[k].body), collision.shapes[k].shape);
    c.shape_bounds[k] = bounding_sphere(c.world_shapes[k]);
  }
  c.obstacle_bounds.resize(c.obstacles.size());
  for (std::size_t o = 0; o < c.obstacles.size(); ++o) c.obstacle_bounds[o] = bounding_sphere(c.obstacles[o]);
}

}  // namespace

void sense_clearance(const Model& model, const CollisionModel& collision, const ClearanceOptions& options,
                     const Data& data, ClearanceData& c) {
  c.min_obstacle = c.min_self = std::numeric_limits<double>::infinity();
  c.priority = 0;
  c.gradient.setZero();
  const bool self = options.self_collision && !collision.self_pairs.empty();
  if (collision.empty() || (c.obstacles.empty() && !self)) return;
  place_shapes(model, collision, data, c);
  std::fill(c.force.begin(), c.force.end(), Vec3::Zero());
  std::fill(c.moment.begin(), c.moment.end(), Vec3::Zero());
  // A pair whose bounding spheres are further apart than the influence distance neither repels
  // nor sets lambda: only its lower bound goes into the smallest clearance (ClearanceData).
  auto culled = [&options](double& smallest, const BoundingSphere& first, const BoundingSphere& second) {
    if (!options.cull || !certainly_beyond(first, second, options.influence)) return false;
    lower_to_bound(smallest, first, second);
    return true;
  };
  // Step 1: each body's own repulsions.
  for (std::size_t k = 0; k < collision.shapes.size(); ++k) {
    const BodyShape& own = collision.shapes[k];
    for (std::size_t o = 0; o < c.obstacles.size(); ++o) {
      const Shape& obstacle = c.obstacles[o];
      if (own.on_floor && obstacle.kind == ShapeKind::half_space) continue;
      if (culled(c.min_obstacle, c.shape_bounds[k], c.obstacle_bounds[o])) continue;
      const Proximity p = proximity(c.world_shapes[k], obstacle);
      c.min_obstacle = std::min(c.min_obstacle, p.distance);
      if (options.avoid && p.distance < options.influence)
        repel(c, own.body, p.on_first, repulsion(options, p.distance) * p.normal);
    }
  }
  if (self)
    for (const auto& [j, k] : collision.self_pairs) {
      if (culled(c.min_self, c.shape_bounds[j], c.shape_bounds[k])) continue;
      const Proximity p = proximity(c.world_shapes[j], c.world_shapes[k]);
      c.min_self = std::min(c.min_self, p.distance);
      if (!options.avoid || p.distance >= options.influence) continue;
      const Vec3 f = repulsion(options, p.distance) * p.normal;
      repel(c, collision.shapes[j].body, p.on_first, f);
      repel(c, collision.shapes[k].body, p.on_second, -f);
    }
  // Nothing within the influence distance: nothing repelled, and lambda and the gradient stay 0
  // without the sweeps (most cycles).
  const double nearest = std::min(c.min_obstacle, c.min_self);
  if (!options.avoid || nearest >= options.influence) return;
  c.priority = clearance_priority(options, nearest);
  // Step 2: children after their parent, so walking backwards hands every message over complete.
  for (int i = model.size() - 1; i >= 0; --i) {
    const int parent = model.joints[i].parent;
    if (parent < 0) continue;
    c.force[parent] += c.force[i];
    c.moment[parent] += c.moment[i];
  }
  // Step 3: every agent from its own frame and its subtree's message.
  for (int i = 0; i < model.size(); ++i) {
    const JointModel& joint = model.joints[i];
    const Frame& frame = data.world_from_body[i];
    const Vec3 axis = world_axis(joint, frame.rotation);
    c.gradient[i] = joint.type == JointType::revolute ? -axis.dot(c.moment[i] - frame.translation.cross(c.force[i]))
                                                      : -axis.dot(c.force[i]);
  }
}

double clearance_energy(const Model& model, const CollisionModel& collision, const ClearanceOptions& options,
                        const std::vector<Shape>& obstacles, const Data& data) {
  auto world = [&](int k) {
    return transformed(world_frame(model, data, collision.shapes[k].body), collision.shapes[k].shape);
  };
  auto term = [&options](double d) { return 0.5 * repulsion(options, d) * repulsion(options, d); };
  double e = 0;
  for (int k = 0; k < static_cast<int>(collision.shapes.size()); ++k)
    for (const Shape& obstacle : obstacles)
      if (!(collision.shapes[k].on_floor && obstacle.kind == ShapeKind::half_space))
        e += term(proximity(world(k), obstacle).distance);
  if (options.self_collision)
    for (const auto& [j, k] : collision.self_pairs) e += term(proximity(world(j), world(k)).distance);
  return e;
}

}  // namespace jointly
