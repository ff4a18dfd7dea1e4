#include <jointly/core/model.hpp>

#include <jointly/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jointly {

double Model::total_mass() const {
  double m = root_body.mass;
  for (const BodyMass& b : bodies) m += b.mass;
  return m;
}

int Model::joint_index(std::string_view joint_name) const {
  for (int i = 0; i < size(); ++i)
    if (joints[i].name == joint_name) return i;
  return -1;
}

const LinkFrame* Model::find_link(std::string_view link_name) const {
  for (const LinkFrame& l : links)
    if (l.name == link_name) return &l;
  return nullptr;
}

std::vector<int> Model::path_from_root(int body) const {
  std::vector<int> path;
  for (int j = body; j >= 0; j = joints[j].parent) path.insert(path.begin(), j);
  return path;
}

void finalize_model(Model& model) {
  const int n = model.size();
  for (int i = 0; i < n; ++i) {
    JointModel& j = model.joints[i];
    if (j.parent >= i) throw std::logic_error("model joints are not sorted parents first");
    if (!(std::abs(j.axis.norm() - 1) <= 1e-9)) throw InputError("joint '" + j.name + "': axis is not a unit vector");
    if (!j.placement.rotation.allFinite() || !j.placement.translation.allFinite() || !(j.lower <= j.upper) ||
        std::isnan(j.lower) || !(j.max_speed > 0 && std::isfinite(j.max_speed)) || !(j.max_acceleration > 0))
      throw InputError("joint '" + j.name + "': a placement, limit or speed that is not a finite number, or an acceleration limit that is not positive");
    j.subtree_end = i + 1;
    j.axis_kind = JointModel::AxisKind::general;
    j.axis_sign = 1;
    for (int k = 0; k < 3; ++k)
      if (std::abs(std::abs(j.axis[k]) - 1) < 1e-15 && j.axis.squaredNorm() - j.axis[k] * j.axis[k] == 0) {
        j.axis_kind = static_cast<JointModel::AxisKind>(k);
        j.axis_sign = j.axis[k] > 0 ? 1 : -1;
      }
    j.placement_is_translation = j.placement.rotation == Mat3::Identity();
  }
  // Depth-first order: a joint's subtree ends where the next joint hangs above it.
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.joints[i].parent;
    if (p >= 0) model.joints[p].subtree_end = std::max(model.joints[p].subtree_end, model.joints[i].subtree_end);
  }
  for (int i = 0; i < n; ++i)
    for (int k = i + 1; k < model.joints[i].subtree_end; ++k)
      if (model.joints[k].parent < i) throw std::logic_error("model joints are not in depth-first order");
  if (model.bodies.size() != model.joints.size()) throw std::logic_error("one body per joint expected");
  auto check_body = [&model](const BodyMass& b) {
    if (!(b.mass >= 0 && std::isfinite(b.mass)) || !b.com.allFinite())
      throw InputError("robot '" + model.name + "': a body mass or centre of mass that is not a finite number");
  };
  check_body(model.root_body);
  for (const BodyMass& b : model.bodies) check_body(b);
}

Data make_data(const Model& model) {
  const int n = model.size();
  Data data;
  data.q = Eigen::VectorXd::Zero(n);
  data.cos_q = Eigen::VectorXd::Ones(n);
  data.sin_q = Eigen::VectorXd::Zero(n);
  data.world_from_body.resize(n);
  data.incremental_moves.assign(n, 0);
  return data;
}

void set_configuration(const Model& model, Data& data, const Eigen::VectorXd& q) {
  data.q = q;
  for (int i = 0; i < model.size(); ++i) {
    data.cos_q[i] = std::cos(q[i]);
    data.sin_q[i] = std::sin(q[i]);
    data.incremental_moves[i] = 0;
  }
}

namespace {

// Joint i's cosine and sine after one more incremental update: exact again every
// kIncrementalMoves updates.
void count_incremental_move(Data& data, int i) {
  if (++data.incremental_moves[i] < kIncrementalMoves) return;
  data.incremental_moves[i] = 0;
  data.cos_q[i] = std::cos(data.q[i]);
  data.sin_q[i] = std::sin(data.q[i]);
}

}  // namespace

void move_joint(const Model& model, Data& data, int i, double dq) {
  data.q[i] += dq;
  if (model.joints[i].type != JointType::revolute) return;
  // A cycle's step is bounded by the speed limit (a few hundredths of a radian), where a short
  // Taylor series is exact to double precision; larger moves take the library functions.
  if (std::abs(dq) > 0.1) {
    data.cos_q[i] = std::cos(data.q[i]);
    data.sin_q[i] = std::sin(data.q[i]);
    data.incremental_moves[i] = 0;
    return;
  }
  const double d2 = dq * dq;
  const double cd = 1 - d2 * (1.0 / 2) * (1 - d2 * (1.0 / 12) * (1 - d2 * (1.0 / 30) * (1 - d2 * (1.0 / 56))));
  const double sd = dq * (1 - d2 * (1.0 / 6) * (1 - d2 * (1.0 / 20) * (1 - d2 * (1.0 / 42) * (1 - d2 * (1.0 / 72)))));
  const double c = data.cos_q[i], s = data.sin_q[i];
  double nc = c * cd - s * sd, ns = s * cd + c * sd;
  const double renorm = 1.5 - 0.5 * (nc * nc + ns * ns);  // one Newton step back to the unit circle
  data.cos_q[i] = nc * renorm;
  data.sin_q[i] = ns * renorm;
  count_incremental_move(data, i);
}

namespace {

// The angle of the unit pair (cos, sin), in (-pi, pi]. The held leg's closure turns its joints by
// corrections of the order of the step squared, where the series of asin is exact to double
// precision at a tenth of atan2's cost.
double angle_of(double cos, double sin) {
  if (cos > 0 && std::abs(sin) < 0.02) {
    const double s2 = sin * sin;
    return sin * (1 + s2 * (1.0 / 6 + s2 * (3.0 / 40 + s2 * (5.0 / 112 + s2 * (35.0 / 1152)))));
  }
  return std::atan2(sin, cos);
}

}  // namespace

void turn_joint(Data& data, int i, double c, double s) {
  const double c0 = data.cos_q[i], s0 = data.sin_q[i];
  data.q[i] += angle_of(c * c0 + s * s0, s * c0 - c * s0);
  data.cos_q[i] = c;
  data.sin_q[i] = s;
  count_incremental_move(data, i);
}

namespace {

// r * rotation about coordinate axis K: column K stays, the two others turn in their plane.
template <int K>
void turn_columns(const Mat3& r, double c, double s, Mat3& out) {
  constexpr int a = (K + 1) % 3, b = (K + 2) % 3;
  out.col(K) = r.col(K);
  out.col(a) = c * r.col(a) + s * r.col(b);
  out.col(b) = c * r.col(b) - s * r.col(a);
}

// out = r * rotation(axis, q).
inline void times_rotation(const JointModel& j, const Mat3& r, double c, double s, Mat3& out) {
  s *= j.axis_sign;
  switch (j.axis_kind) {
    case JointModel::AxisKind::x: turn_columns<0>(r, c, s, out); return;
    case JointModel::AxisKind::y: turn_columns<1>(r, c, s, out); return;
    case JointModel::AxisKind::z: turn_columns<2>(r, c, s, out); return;
    case JointModel::AxisKind::general: out.noalias() = r * axis_rotation(j.axis, c, s); return;
  }
}

// The joint's own transform, written into `local`.
inline void local_transform(const JointModel& j, double q, double c, double s, Frame& local) {
  if (j.type == JointType::prismatic) {
    local.rotation = j.placement.rotation;
    local.translation = j.placement.act(j.axis * q);
  } else {
    times_rotation(j, j.placement.rotation, c, s, local.rotation);
    local.translation = j.placement.translation;
  }
}

}  // namespace

void forward_kinematics(const Model& model, Data& data) { forward_kinematics(model, data, 0, model.size()); }

void forward_kinematics(const Model& model, Data& data, int first, int last) {
  for (int i = first; i < last; ++i) {
    const JointModel& j = model.joints[i];
    const Frame& parent = world_frame(model, data, j.parent);
    Frame& world = data.world_from_body[i];
    if (j.type == JointType::revolute && j.placement_is_translation) {
      times_rotation(j, parent.rotation, data.cos_q[i], data.sin_q[i], world.rotation);
      world.translation.noalias() = parent.rotation * j.placement.translation;
      world.translation += parent.translation;
    } else {
      Frame local;
      local_transform(j, data.q[i], data.cos_q[i], data.sin_q[i], local);
      world.rotation.noalias() = parent.rotation * local.rotation;
      world.translation.noalias() = parent.rotation * local.translation;
      world.translation += parent.translation;
    }
  }
}

const Frame& world_frame(const Model& model, const Data& data, int body) {
  return body < 0 ? model.world_from_root : data.world_from_body[body];
}

Vec3 world_point(const Model& model, const Data& data, const BodyPoint& p) {
  return world_frame(model, data, p.body).act(p.point);
}

Frame link_world_frame(const Model& model, const Data& data, const LinkFrame& link) {
  return world_frame(model, data, link.body) * link.offset;
}

Vec3 center_of_mass(const Model& model, const Data& data) {
  Vec3 moment = model.root_body.mass * model.world_from_root.act(model.root_body.com);
  for (int i = 0; i < model.size(); ++i)
    moment += model.bodies[i].mass * data.world_from_body[i].act(model.bodies[i].com);
  return moment / model.total_mass();
}

}  // namespace jointly
