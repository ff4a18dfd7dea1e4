// One evolution run as `jointly evolve` makes it, shared by `evolve` and `study`: the config's
// optimiser on its scenario (or an island of it), checkpoints every checkpoint_every generations,
// resume from the checkpoint, the held-out judge, and the result files in the config's output
// directory: alpha.json, history.csv and checkpoint.json (on islands checkpoint-island-R.json and,
// from rank 0, islands.csv).
#pragma once

#include <jointly/evolve/gain_problem.hpp>
#include <jointly/evolve/island_network.hpp>
#include <jointly/runs/run_config.hpp>

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace jointly {

// What decides a run's result: the config less where it is written and how many threads run it.
// alpha.json records it; a checkpoint resumes only under the same.
Json result_config(const RunConfig& c);

// Sees the latest generation record once the run has started or resumed, then every new one;
// `evaluations_at_start` is the count the run started (or resumed) from.
using EvolutionProgress = std::function<void(const GenerationRecord& latest, long evaluations_at_start)>;

struct EvolutionEnd {
  bool paused = false;
  bool leader = true;  // on islands, rank 0: the one that reports and writes the results
  int generation = 0;  // the last one made
  std::string alpha_path;  // written when finished, by the leader
  Evaluation champion;
  std::optional<std::size_t> island;  // where the champion came from, on islands
};

// Every file a run of `config` may write into its output directory from this process: the
// checkpoint (one per island), and the result files where this process writes them (rank 0 of
// the islands, or the one process of a run).
std::vector<std::string> evolution_output_files(const RunConfig& config, const IslandNetwork* network = nullptr);

class Evolution {
 public:
  // Builds the problem, its held-out judge and the optimiser; nothing runs yet. The robot (shared
  // read-only) and the network (islands; null for one run) must outlive the evolution.
  Evolution(const Robot& robot, const RunConfig& config, IslandNetwork* network = nullptr);

  long budget() const { return optimizer_->budget(); }
  // Whether the output directory holds a checkpoint a run(resume = true) would continue from.
  bool has_checkpoint() const;

  // Creates the output directory, checks every output file (check_outputs, against the config's
  // input files), starts afresh or (with `resume`, when the directory holds a
  // checkpoint) continues from the checkpoint, and steps until the optimiser is finished or
  // `pause_after` steps (> 0) were made; then writes the checkpoint and, when finished, the result.
  EvolutionEnd run(bool resume, int pause_after, const EvolutionProgress& progress);

 private:
  using HeldoutCurve = std::map<int, double>;  // the champion's held-out fitness by generation

  HeldoutCurve start_or_resume(bool resume);
  void save() const;
  void judge_champion();
  EvolutionEnd finish();

  const Robot& robot_;
  RunConfig config_;
  std::optional<GainProblem> judge_;
  IslandNetwork* network_;
  const Island* island_ = nullptr;
  std::unique_ptr<Optimizer> optimizer_;
  std::filesystem::path dir_, checkpoint_;
  bool judges_curve_;
  HeldoutCurve curve_;
};

}  // namespace jointly
