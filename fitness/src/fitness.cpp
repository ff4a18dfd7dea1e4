#include <jointly/fitness/fitness.hpp>

#include <jointly/core/error.hpp>

#include <algorithm>

namespace jointly {

FitnessKind fitness_kind(const std::string& name, const std::string& where) {
  if (name == "time") return FitnessKind::time;
  if (name == "distance") return FitnessKind::distance;
  if (name == "energy") return FitnessKind::energy;
  if (name == "speed_error") return FitnessKind::speed_error;
  throw InputError(where + ": unknown fitness '" + name + "' (time, distance, energy or speed_error)");
}

std::string_view fitness_name(FitnessKind kind) {
  switch (kind) {
    case FitnessKind::time: return "time";
    case FitnessKind::distance: return "distance";
    case FitnessKind::energy: return "energy";
    case FitnessKind::speed_error: return "speed_error";
  }
  return "unknown";
}

double metric_of(const MotionMetrics& m, FitnessKind kind) {
  switch (kind) {
    case FitnessKind::time: return m.time;
    case FitnessKind::distance: return m.distance;
    case FitnessKind::energy: return m.energy;
    case FitnessKind::speed_error: return m.speed_error;
  }
  return 0;
}

double episode_score(const EpisodeResult& r, FitnessKind kind) {
  if (r.outcome == Outcome::reached) return std::min(metric_of(r.metrics, kind), kReachedCap);
  return kMissPenalty + kMissPerMetre * r.final_distance;
}

Evaluator::Evaluator(const Robot& robot, Scenario scenario, FitnessKind kind)
    : robot_(robot), scenario_(std::move(scenario)), kind_(kind), episodes_(scenario_episodes(robot, scenario_)),
      q0_(posture(robot, scenario_.start_posture.empty() ? robot.start_posture : scenario_.start_posture,
                  key_path(scenario_.source, "start_posture"))) {}

EpisodeResult Evaluator::run(const Gains& gains, const EpisodeSpec& episode) const {
  const Controller controller = stance_controller(robot_, q0_, gains, episode.failed);
  MetricsRecorder recorder(robot_.model, controller.period);
  Task task = point_task(episode.target);
  task.speed = scenario_.speed;
  const Episode e = run_episode(robot_.model, controller, q0_, task, scenario_.episode,
                                [&recorder](const CycleState& s) { recorder.observe(s); });
  return {e.outcome, e.final_distance, recorder.metrics()};
}

Evaluation Evaluator::evaluate(const Gains& gains) const {
  std::vector<EpisodeResult> results;
  for (const EpisodeSpec& spec : episodes_) results.push_back(run(gains, spec));
  return aggregate(results);
}

Evaluation Evaluator::aggregate(const std::vector<EpisodeResult>& results) const {
  Evaluation ev;
  for (const EpisodeResult& r : results) {
    const double score = episode_score(r, kind_);
    ev.fitness += score;
    ev.worst = std::max(ev.worst, score);
    for (FitnessKind k : kFitnessKinds) ev.fitness_by_kind[static_cast<int>(k)] += episode_score(r, k);
    ev.reached += r.outcome == Outcome::reached;
    ev.mean.time += r.metrics.time;
    ev.mean.distance += r.metrics.distance;
    ev.mean.energy += r.metrics.energy;
    ev.mean.smoothness += r.metrics.smoothness;
    ev.mean.speed_error += r.metrics.speed_error;
  }
  ev.episodes = static_cast<int>(results.size());
  const double n = std::max(1, ev.episodes);
  ev.fitness /= n;
  for (double& f : ev.fitness_by_kind) f /= n;
  ev.mean = {ev.mean.time / n, ev.mean.distance / n, ev.mean.energy / n, ev.mean.smoothness / n,
             ev.mean.speed_error / n};
  return ev;
}

Json metrics_json(const MotionMetrics& m) {
  return {{"time_s", m.time}, {"distance_m", m.distance}, {"energy_J", m.energy}, {"smoothness", m.smoothness},
          {"speed_error_mps", m.speed_error}};
}

MotionMetrics metrics_from_json(const Json& j, const std::string& where) {
  require_object(j, where, {"time_s", "distance_m", "energy_J", "smoothness", "speed_error_mps"});
  auto number = [&](const char* key) { return finite_number(required(j, key, where), key_path(where, key)); };
  return {number("time_s"), number("distance_m"), number("energy_J"), number("smoothness"), number("speed_error_mps")};
}

Json fitness_by_kind_json(const Evaluation& e) {
  Json j = Json::object();
  for (FitnessKind k : kFitnessKinds) j[std::string(fitness_name(k))] = e.fitness_by_kind[static_cast<int>(k)];
  return j;
}

}  // namespace jointly
