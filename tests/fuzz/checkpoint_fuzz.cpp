// GA checkpoints, read as `jointly evolve --resume` reads OUT/checkpoint.json: the file parsed,
// then validated by restore_checkpoint() against the run config it records (read as a run config
// of its own, on HRP-2), as a resume validates it against the user's config. An accepted state
// must be one the GA can go on from: every number finite, a champion and a history to continue,
// genomes of one length.
#include "fuzz_support.hpp"

#include <jointly/evolve/checkpoint.hpp>
#include <jointly/evolve/gain_problem.hpp>
#include <jointly/evolve/ga.hpp>
#include <jointly/runs/run_config.hpp>

namespace {

void check_evaluation(const jointly::Evaluation& e, const std::string& what) {
  using jointly::fuzz::require_finite;
  require_finite(e.fitness, what + " fitness");
  require_finite(e.worst, what + " worst");
  require_finite(e.mean.time, what + " time");
  require_finite(e.mean.distance, what + " distance");
  require_finite(e.mean.energy, what + " energy");
  require_finite(e.mean.smoothness, what + " smoothness");
  require_finite(e.mean.max_path_deviation, what + " max_path_deviation");
  require_finite(e.mean.mean_path_deviation, what + " mean_path_deviation");
  require_finite(e.mean.chatter, what + " chatter");
  require_finite(e.mean.chatter_worst_joint, what + " chatter_worst_joint");
  require_finite(e.largest.chatter, what + " largest chatter");
  require_finite(e.largest.chatter_worst_joint, what + " largest chatter_worst_joint");
  for (double f : e.fitness_by_kind) require_finite(f, what + " fitness_by_kind");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace jointly;
  const std::string path = fuzz::write_file("checkpoint.json", data, size);
  GaState s;
  const bool ok = fuzz::accepted([&] {
    const Json j = read_json_file(path);
    const auto config = j.is_object() ? j.find("config") : j.end();
    if (config == j.end()) throw InputError(path + ": no config");
    const RunConfig c = parse_run_config(*config, key_path(path, "config"), fuzz::temp_dir());
    if (!c.robot.empty() && c.robot != "hrp2") throw InputError(path + ": the fuzz target resumes HRP-2 runs only");
    Ga ga(GainProblem(Evaluator(fuzz::hrp2(), c.scenario, c.fitness), c.gene_min, c.gene_max), c.ga, c.seed);
    restore_checkpoint(ga, j, path, *config);
    s = ga.state();
  });
  if (!ok) return 0;
  fuzz::require(s.generation >= 0 && s.evaluations >= 0 && s.stalled >= 0, "counters are not negative");
  fuzz::require(!s.population.empty(), "the population is not empty");
  fuzz::require(!s.history.empty(), "the history is not empty");
  const std::size_t genes = s.population.front().genes.size();
  fuzz::require(genes > 0, "genomes are not empty");
  for (const Individual& i : s.population) {
    fuzz::require(i.genes.size() == genes, "genomes have one length");
    for (double g : i.genes) fuzz::require_finite(g, "gene");
    check_evaluation(i.evaluation, "individual");
  }
  for (const GenerationRecord& r : s.history) {
    fuzz::require_finite(r.best, "history best");
    fuzz::require_finite(r.mean, "history mean");
    check_evaluation(r.champion, "history champion");
  }
  return 0;
}
