#include <jointly/fitness/fitness.hpp>

#include <jointly/core/error.hpp>

#include <algorithm>
#include <cmath>

namespace jointly {

FitnessKind fitness_kind(const std::string& name, const std::string& where) {
  if (name == "time") return FitnessKind::time;
  if (name == "distance") return FitnessKind::distance;
  if (name == "energy") return FitnessKind::energy;
  if (name == "deviation") return FitnessKind::deviation;
  if (name == "chatter") return FitnessKind::chatter;
  if (name == "speed_error") return FitnessKind::speed_error;
  throw InputError(where + ": unknown fitness '" + name + "' (time, distance, energy, deviation, chatter or speed_error)");
}

std::string_view fitness_name(FitnessKind kind) {
  switch (kind) {
    case FitnessKind::time: return "time";
    case FitnessKind::distance: return "distance";
    case FitnessKind::energy: return "energy";
    case FitnessKind::deviation: return "deviation";
    case FitnessKind::chatter: return "chatter";
    case FitnessKind::speed_error: return "speed_error";
  }
  return "unknown";
}

double metric_of(const MotionMetrics& m, FitnessKind kind) {
  switch (kind) {
    case FitnessKind::time: return m.time;
    case FitnessKind::distance: return m.distance;
    case FitnessKind::energy: return m.energy;
    case FitnessKind::deviation: return m.mean_path_deviation;
    case FitnessKind::chatter: return m.chatter;
    case FitnessKind::speed_error: return m.speed_error;
  }
  return 0;
}

double ChatterBounds::excess(const MotionMetrics& m) const {
  return std::max(0.0, m.chatter - mean) / mean + std::max(0.0, m.chatter_worst_joint - worst_joint) / worst_joint;
}

double episode_score(const EpisodeResult& r, FitnessKind kind, const ChatterBounds& bounds) {
  if (r.outcome == Outcome::reached) {
    if (!bounds.any()) return std::min(metric_of(r.metrics, kind), kReachedCap);
    const double excess = bounds.excess(r.metrics);
    if (excess == 0) return std::min(metric_of(r.metrics, kind), kSmoothCap);
    return kSmoothCap + (kReachedCap - kSmoothCap) * excess / (1 + excess);
  }
  return kMissPenalty + kMissPerMetre * r.final_distance;
}

Evaluator::Evaluator(const Robot& robot, Scenario scenario, FitnessKind kind, ChatterBounds bounds)
    : robot_(robot), scenario_(std::move(scenario)), kind_(kind), bounds_(bounds), episodes_(scenario_episodes(robot, scenario_)), fixed_episodes_(episodes_.size()),
      q0_(posture(robot, scenario_.start_posture.empty() ? robot.start_posture : scenario_.start_posture,
                  key_path(scenario_.source, "start_posture"))),
      stance_(stance_controller(robot, q0_, robot.default_gains)) {}

void Evaluator::set_sampled_episodes(const std::vector<EpisodeSpec>& sampled) {
  episodes_.resize(fixed_episodes_);
  episodes_.insert(episodes_.end(), sampled.begin(), sampled.end());
}

EpisodeResult Evaluator::run(const Gains& gains, const EpisodeSpec& episode) const {
  const Controller controller = with_gains(stance_, gains, episode.failed);
  MetricsRecorder recorder(robot_.model, controller.period, episode.task);
  const Episode e = run_episode(robot_.model, controller, q0_, episode.task, scenario_.episode,
                                [&recorder](const CycleState& s) { recorder.observe(s); });
  return {e.outcome, e.final_distance, recorder.metrics(), std::min(e.min_clearance_obstacles, e.min_clearance_self),
          recorder.worst_reversing_joint()};
}

Evaluation Evaluator::evaluate(const Gains& gains) const {
  std::vector<EpisodeResult> results;
  for (const EpisodeSpec& spec : episodes_) results.push_back(run(gains, spec));
  return aggregate(results);
}

namespace {

// Applies `f(field of a, field of b)` to every metric, in the order of MotionMetrics.
template <class F>
void for_each_metric(MotionMetrics& a, const MotionMetrics& b, F f) {
  f(a.time, b.time);
  f(a.distance, b.distance);
  f(a.energy, b.energy);
  f(a.smoothness, b.smoothness);
  f(a.max_path_deviation, b.max_path_deviation);
  f(a.mean_path_deviation, b.mean_path_deviation);
  f(a.chatter, b.chatter);
  f(a.chatter_worst_joint, b.chatter_worst_joint);
  f(a.speed_error, b.speed_error);
}

}  // namespace

Evaluation Evaluator::aggregate(const std::vector<EpisodeResult>& results) const {
  Evaluation ev;
  for (const EpisodeResult& r : results) {
    const double score = episode_score(r, kind_, bounds_);
    ev.fitness += score;
    ev.worst = std::max(ev.worst, score);
    for (std::size_t k = 0; k < kFitnessKinds.size(); ++k) ev.fitness_by_kind[k] += episode_score(r, kFitnessKinds[k], bounds_);
    ev.reached += r.outcome == Outcome::reached;
    ev.collided += r.outcome == Outcome::collided;
    ev.min_clearance = std::min(ev.min_clearance, r.min_clearance);
    for_each_metric(ev.mean, r.metrics, [](double& sum, double v) { sum += v; });
    for_each_metric(ev.largest, r.metrics, [](double& most, double v) { most = std::max(most, v); });
  }
  ev.episodes = static_cast<int>(results.size());
  const double n = std::max(1, ev.episodes);
  ev.fitness /= n;
  for (double& f : ev.fitness_by_kind) f /= n;
  for_each_metric(ev.mean, ev.mean, [n](double& sum, double) { sum /= n; });
  return ev;
}

Json metrics_json(const MotionMetrics& m) {
  return {{"time_s", m.time},
          {"distance_m", m.distance},
          {"energy_J", m.energy},
          {"smoothness", m.smoothness},
          {"max_path_deviation_m", m.max_path_deviation},
          {"mean_path_deviation_m", m.mean_path_deviation},
          {"chatter", m.chatter},
          {"chatter_worst_joint", m.chatter_worst_joint},
          {"speed_error_mps", m.speed_error}};
}

void put_worst_reversing_joint(Json& j, const Model& model, const WorstReversingJoint& w) {
  if (w.joint >= 0) j["chatter_worst_joint_name"] = model.joints[w.joint].name;
  j["chatter_worst_joint_reversals"] = w.reversals;
}

MotionMetrics metrics_from_json(const Json& j, const std::string& where) {
  require_object(j, where, {"time_s", "distance_m", "energy_J", "smoothness", "max_path_deviation_m",
                            "mean_path_deviation_m", "chatter", "chatter_worst_joint", "speed_error_mps"});
  auto number = [&](const char* key) { return finite_number(required(j, key, where), key_path(where, key)); };
  return {number("time_s"),     number("distance_m"),           number("energy_J"),
          number("smoothness"), number("max_path_deviation_m"), number("mean_path_deviation_m"),
          number("chatter"),    number("chatter_worst_joint"),  number("speed_error_mps")};
}

Json fitness_by_kind_json(const Evaluation& e) {
  Json j = Json::object();
  for (std::size_t k = 0; k < kFitnessKinds.size(); ++k) j[std::string(fitness_name(kFitnessKinds[k]))] = e.fitness_by_kind[k];
  return j;
}

void put_collisions(Json& j, const Evaluation& e) {
  j["collided"] = e.collided;
  if (std::isfinite(e.min_clearance)) j["min_clearance_m"] = e.min_clearance;
}

void read_collisions(const Json& j, const std::string& where, Evaluation& e) {
  if (j.contains("collided"))
    e.collided = static_cast<int>(integer_within(j["collided"], key_path(where, "collided"), 0, e.episodes));
  if (j.contains("min_clearance_m"))
    e.min_clearance = finite_number(j["min_clearance_m"], key_path(where, "min_clearance_m"));
}

}  // namespace jointly
