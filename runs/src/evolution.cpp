#include "evolution.hpp"

#include <jointly/core/error.hpp>
#include <jointly/evolve/checkpoint.hpp>
#include <jointly/runs/output.hpp>

#include <algorithm>
#include <iostream>
#include <sstream>

namespace jointly {
namespace {

namespace fs = std::filesystem;

using HeldoutCurve = std::map<int, double>;

Json curve_json(const HeldoutCurve& curve) {
  Json j = Json::array();
  for (const auto& [generation, fitness] : curve) j.push_back({generation, fitness});
  return j;
}

// A checkpoint keeps the held-out curve (its "run" part), so that a resumed run writes the
// history an uninterrupted one does.
HeldoutCurve curve_from_json(const Json& run, const std::string& where) {
  HeldoutCurve curve;
  if (run.is_null()) return curve;
  require_object(run, where, {"heldout_curve"});
  const std::string at = key_path(where, "heldout_curve");
  const Json& points = array(required(run, "heldout_curve", where), at, "[generation, fitness] pairs");
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::string point = at + "[" + std::to_string(k) + "]";
    const Json& p = array(points[k], point, "[generation, fitness]");
    if (p.size() != 2) throw InputError(point + ": expected [generation, fitness], got " + shown(p));
    curve[static_cast<int>(integer_within(p[0], point + "[0]", 0, kMaxGenerations))] = finite_number(p[1], point + "[1]");
  }
  return curve;
}

// One row per generation; with a held-out judge, its fitness where the curve has one.
std::string history_csv(const std::vector<GenerationRecord>& history, const HeldoutCurve* curve) {
  std::ostringstream s;
  s.precision(17);
  s << "generation,evaluations,best_fitness,mean_fitness,reached,episodes,time_s,distance_m,energy_J,smoothness,chatter,"
       "chatter_worst_joint" << (curve ? ",heldout_fitness" : "") << "\n";
  for (const GenerationRecord& r : history) {
    const MotionMetrics& m = r.champion.mean;
    s << r.generation << ',' << r.evaluations << ',' << r.best << ',' << r.mean << ',' << r.champion.reached << ','
      << r.champion.episodes << ',' << m.time << ',' << m.distance << ',' << m.energy << ',' << m.smoothness << ','
      << m.chatter << ',' << m.chatter_worst_joint;
    if (curve) {
      s << ',';
      if (const auto it = curve->find(r.generation); it != curve->end()) s << it->second;
    }
    s << '\n';
  }
  return s.str();
}

Json evaluation_json(const Evaluation& e) {
  Json j = {{"fitness", e.fitness}, {"worst", e.worst}, {"episodes", e.episodes}, {"reached", e.reached},
            {"metrics", metrics_json(e.mean)}, {"largest_metrics", metrics_json(e.largest)},
            {"fitness_by_kind", fitness_by_kind_json(e)}};
  put_collisions(j, e);
  return j;
}

Json alpha_json(const Robot& robot, const RunConfig& c, const GainProblem& problem, const Individual& champion,
                const std::optional<Evaluation>& heldout) {
  const Evaluation& e = champion.evaluation;
  Json j = {{"robot", robot.model.name},
          {"fitness", {{"name", fitness_name(c.fitness)}, {"value", e.fitness}, {"worst", e.worst},
                       {"episodes", e.episodes}, {"reached", e.reached}}},
          {"metrics", metrics_json(e.mean)},
          {"largest_metrics", metrics_json(e.largest)},
          {"fitness_by_kind", fitness_by_kind_json(e)},
          {"seed", c.seed},
          {"config", result_config(c)},
          {"gains", gains_json(robot, problem.gains(champion.genes))}};
  put_collisions(j["fitness"], e);
  if (heldout) j["heldout"] = evaluation_json(*heldout);
  return j;
}

// The champion on the held-out episodes, its episodes evaluated in parallel.
Evaluation judged(const GainProblem& judge, const Individual& champion, int threads) {
  std::vector<Individual> one{{champion.genes, {}}};
  judge.evaluate_all(one, threads);
  return one.front().evaluation;
}

std::string islands_csv(const std::vector<IslandReport>& reports) {
  std::ostringstream s;
  s.precision(17);
  s << "island,generation,evaluations,best_fitness,mean_fitness,migrants_in,migrants_out\n";
  for (std::size_t k = 0; k < reports.size(); ++k) {
    auto migration = reports[k].migrations.begin();
    for (const GenerationRecord& r : reports[k].history) {
      int in = 0, out = 0;
      if (migration != reports[k].migrations.end() && migration->generation == r.generation) {
        in = migration->in;
        out = migration->out;
        ++migration;
      }
      s << k << ',' << r.generation << ',' << r.evaluations << ',' << r.best << ',' << r.mean << ',' << in << ',' << out << '\n';
    }
  }
  return s.str();
}

// A run with several objectives: its Pareto front, every member with its metrics on the training
// episodes and, with a judge, on the held-out ones, and the hypervolume it dominates up to the
// start (the default gains) on each. front.json's members are gains files (`reach --alpha
// front.json#K`); front.csv has one row a member.
std::vector<OutputFile> front_files(const Robot& robot, const RunConfig& c, const PagmoOptimizer& optimizer,
                                    const std::optional<GainProblem>& judge, const fs::path& dir) {
  const GainProblem& problem = *optimizer.problem().extract<GainProblem>();
  const std::vector<Individual> front = optimizer.front();
  std::vector<Individual> heldout;  // the members, then the start
  if (judge) {
    for (const Individual& i : front) heldout.push_back({i.genes, {}});
    heldout.push_back({optimizer.first().genes, {}});
    judge->evaluate_all(heldout, c.threads);
  }
  Json names = Json::array();
  for (FitnessKind kind : c.objectives) names.push_back(fitness_name(kind));
  auto values_of = [&](const std::vector<Individual>& individuals, std::size_t count) {
    std::vector<std::vector<double>> values;
    for (std::size_t k = 0; k < count; ++k) values.push_back(optimizer.objective_values(individuals[k].evaluation));
    return values;
  };
  const std::vector<std::vector<double>> train = values_of(front, front.size());
  const std::vector<double> reference = optimizer.objective_values(optimizer.first().evaluation);
  Json volume = {{"reference", "the default gains"}, {"train", {{"at", reference}, {"value", hypervolume(train, reference)}}}};
  if (judge) {
    const std::vector<double> at = optimizer.objective_values(heldout.back().evaluation);
    volume["heldout"] = {{"at", at}, {"value", hypervolume(values_of(heldout, front.size()), at)}};
  }
  std::ostringstream csv;
  csv.precision(17);
  csv << "member";
  for (const Json& name : names) csv << ',' << name.get<std::string>();
  csv << ",reached,episodes,time_s,distance_m,energy_J,smoothness,chatter";
  if (judge) {
    for (const Json& name : names) csv << ",heldout_" << name.get<std::string>();
    csv << ",heldout_reached,heldout_episodes";
  }
  csv << '\n';
  Json members = Json::array();
  for (std::size_t k = 0; k < front.size(); ++k) {
    const Evaluation& e = front[k].evaluation;
    Json member = {{"objectives", train[k]}, {"train", evaluation_json(e)}, {"gains", gains_json(robot, problem.gains(front[k].genes))}};
    const MotionMetrics& m = e.mean;
    csv << k;
    for (double v : train[k]) csv << ',' << v;
    csv << ',' << e.reached << ',' << e.episodes << ',' << m.time << ',' << m.distance << ',' << m.energy << ','
        << m.smoothness << ',' << m.chatter;
    if (judge) {
      const Evaluation& h = heldout[k].evaluation;
      member["heldout"] = evaluation_json(h);
      for (double v : optimizer.objective_values(h)) csv << ',' << v;
      csv << ',' << h.reached << ',' << h.episodes;
    }
    csv << '\n';
    members.push_back(std::move(member));
  }
  const Json front_json = {{"robot", robot.model.name}, {"objectives", names}, {"seed", c.seed},
                           {"evaluations", optimizer.evaluations()}, {"config", result_config(c)},
                           {"hypervolume", volume}, {"members", members}};
  const std::string front_path = (dir / "front.json").string();
  return {{(dir / "front.csv").string(), csv.str()}, {front_path, json_output_text(front_json, front_path)}};
}

// The files of a finished run, written together; on islands by rank 0, for the best island.
struct RunResult {
  const Individual& champion;
  const std::vector<GenerationRecord>& history;
  std::optional<Evaluation> heldout;  // the champion on the held-out episodes, if any
  const HeldoutCurve* curve;          // history.csv's heldout_fitness column, if any
  std::optional<std::size_t> island;
  std::string islands_csv;
  std::vector<OutputFile> front;  // front.json and front.csv, with several objectives
};

// Writes the result files; the path of alpha.json.
std::string write_result(const Robot& robot, const RunConfig& c, const GainProblem& problem, const fs::path& dir,
                         const RunResult& r) {
  Json alpha = alpha_json(robot, c, problem, r.champion, r.heldout);
  std::vector<OutputFile> files = r.front;
  files.push_back({(dir / "history.csv").string(), history_csv(r.history, r.curve)});
  if (r.island) {
    alpha["island"] = *r.island;
    files.push_back({(dir / "islands.csv").string(), r.islands_csv});
  }
  const std::string alpha_path = (dir / "alpha.json").string();
  files.push_back({alpha_path, json_output_text(alpha, alpha_path)});  // last: a run with alpha.json is whole
  write_files_atomically(files);
  return alpha_path;
}

}  // namespace

Json result_config(const RunConfig& c) {
  Json j = c.source;
  j["seed"] = c.seed;
  j.erase("threads");
  j.erase("output");
  return j;
}

std::vector<std::string> evolution_output_files(const RunConfig& config, const IslandNetwork* network) {
  const fs::path dir = config.output;
  const std::string checkpoint = network ? "checkpoint-island-" + std::to_string(network->rank()) + ".json" : "checkpoint.json";
  std::vector<std::string> files = {(dir / checkpoint).string()};
  if (network && network->rank() != 0) return files;
  for (const char* name : {"alpha.json", "history.csv"}) files.push_back((dir / name).string());
  if (network) files.push_back((dir / "islands.csv").string());
  if (!config.objectives.empty())
    for (const char* name : {"front.json", "front.csv"}) files.push_back((dir / name).string());
  return files;
}

Evolution::Evolution(const Robot& robot, const RunConfig& config, IslandNetwork* network)
    : robot_(robot), config_(config), network_(network), dir_(config.output) {
  const RunConfig& c = config_;
  GainProblem gain_problem(Evaluator(robot, c.scenario, c.fitness, c.chatter_bounds), c.gene_min, c.gene_max, c.seed);
  if (has_heldout(c.scenario))
    judge_.emplace(heldout_evaluator(robot, c.scenario, c.fitness, c.seed, c.chatter_bounds), c.gene_min, c.gene_max);
  const Genes start = gain_problem.genes(robot.default_gains);
  if (network_) {
    std::unique_ptr<Island> own = make_island(c, std::move(gain_problem), start, *network_);
    island_ = own.get();
    optimizer_ = polished(c, std::move(own));
  } else {
    optimizer_ = make_optimizer(c, std::move(gain_problem), start);
  }
  checkpoint_ = evolution_output_files(config_, network_).front();
  // One run judges its champion every heldout_every generations (the curve, kept in its
  // checkpoint); islands judge only the final champion of the best island.
  judges_curve_ = judge_ && !network_;
}

// Continues from the checkpoint when asked to and there is one, else starts afresh. Islands decide
// together, before any of them says anything, and every one resumes or none: they resume when each
// has its checkpoint, start afresh when none has one (rank 0 says so), and are refused otherwise:
// a checkpoint missing (as under more ranks than the run had islands) or refused on any island
// stops them all before they wait for each other at the first migration, rank 0 giving the first
// reason in rank order as the one line, the others exiting quietly.
Evolution::HeldoutCurve Evolution::start_or_resume(bool resume) {
  const bool mine = resume && has_checkpoint();
  const bool any = network_ ? !network_->all(!mine) : mine;
  std::string refused;
  HeldoutCurve curve;
  try {
    if (any) {
      if (!mine)
        throw InputError("--resume: " + dir_.string() + " has checkpoints of other islands but no " +
                         checkpoint_.filename().string() + " (resume under as many ranks as the run had islands)");
      const std::string where = checkpoint_.string();
      const Json run = restore_checkpoint(*optimizer_, read_json_file(where), where, result_config(config_));
      curve = curve_from_json(run, key_path(where, "run"));
    } else {
      if (resume && (!network_ || network_->rank() == 0))
        std::cerr << "jointly: no checkpoint in " << dir_.string() << ", starting afresh\n";
      optimizer_->start(config_.threads);
    }
  } catch (const InputError& e) {
    if (!network_) throw;
    refused = e.what();
  }
  if (network_ && !network_->all(refused.empty())) {
    // Rank 0 says it here rather than main(), and before a barrier, so that the line is written
    // before any rank exits: mpirun ends every rank once one exits with an error, and what a
    // rank it ends had not yet written is lost.
    const std::vector<std::string> reasons = network_->gather(refused);  // rank 0's: every island's
    if (network_->rank() == 0) {
      refused = *std::find_if(reasons.begin(), reasons.end(), [](const std::string& r) { return !r.empty(); });
      std::cerr << "jointly: " << refused << std::endl;
    }
    network_->all(true);
    throw InputErrorReportedElsewhere(refused.empty() ? "--resume: refused (rank 0 says why)" : refused);
  }
  return curve;
}

bool Evolution::has_checkpoint() const {
  std::error_code ec;
  return fs::exists(fs::symlink_status(checkpoint_, ec));
}

void Evolution::save() const {
  const Json run = judges_curve_ ? Json{{"heldout_curve", curve_json(curve_)}} : Json(nullptr);
  write_json_atomically(checkpoint_.string(), checkpoint_json(*optimizer_, result_config(config_), run));
}

void Evolution::judge_champion() {
  if (!judges_curve_ || optimizer_->history().empty()) return;  // NLopt records nothing before its step
  const int generation = optimizer_->history().back().generation;
  if (config_.heldout_every > 0 && generation % config_.heldout_every == 0)
    curve_[generation] = judged(*judge_, optimizer_->champion(), config_.threads).fitness;
}

EvolutionEnd Evolution::run(bool resume, int pause_after, const EvolutionProgress& progress) {
  const RunConfig& c = config_;
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw InputError(c.output + ": cannot create the output directory");
  check_outputs(evolution_output_files(c, network_), c.inputs);  // before the first evaluation, not at the first checkpoint

  const bool leader = !network_ || network_->rank() == 0;
  curve_ = start_or_resume(resume);
  if (!resume || curve_.empty()) judge_champion();
  const long evaluations_at_start = optimizer_->evaluations();
  if (leader && progress && !optimizer_->history().empty()) progress(optimizer_->history().back(), evaluations_at_start);
  optimizer_->on_record([&](const GenerationRecord& r) {
    if (leader && progress) progress(r, evaluations_at_start);
  });
  for (int steps = 0; !optimizer_->finished(); ++steps) {
    if (pause_after > 0 && steps == pause_after) {
      save();
      return {true, leader, optimizer_->history().back().generation, {}, {}, std::nullopt};
    }
    optimizer_->step(c.threads);
    judge_champion();
    const int generation = optimizer_->history().back().generation;
    if (optimizer_->pausable() && c.checkpoint_every > 0 && generation % c.checkpoint_every == 0) save();
  }
  if (optimizer_->pausable()) save();
  return finish();
}

EvolutionEnd Evolution::finish() {
  const GainProblem& problem = *optimizer_->problem().extract<GainProblem>();
  auto heldout = [&](const Individual& champion) {
    return judge_ ? std::optional<Evaluation>(judged(*judge_, champion, config_.threads)) : std::nullopt;
  };
  const int generation = optimizer_->history().empty() ? 0 : optimizer_->history().back().generation;
  if (!network_) {
    const Individual& champion = optimizer_->champion();
    const auto* pagmo = dynamic_cast<const PagmoOptimizer*>(optimizer_.get());
    std::vector<OutputFile> front;
    if (pagmo && !pagmo->objectives().empty()) front = front_files(robot_, config_, *pagmo, judge_, dir_);
    const std::string alpha = write_result(robot_, config_, problem, dir_,
                                           {champion, optimizer_->history(), heldout(champion), judges_curve_ ? &curve_ : nullptr,
                                            std::nullopt, "", std::move(front)});
    return {false, true, generation, alpha, champion.evaluation, std::nullopt};
  }
  const std::vector<IslandReport> reports = gather_reports(*network_, *optimizer_, island_->migrations());
  if (network_->rank() != 0) return {false, false, generation, {}, {}, std::nullopt};
  const std::size_t best = best_island(reports);
  const Individual& champion = reports[best].champion;
  const std::string alpha = write_result(robot_, config_, problem, dir_,
                                         {champion, reports[best].history, heldout(champion), nullptr, best, islands_csv(reports), {}});
  return {false, true, generation, alpha, champion.evaluation, best};
}

}  // namespace jointly
