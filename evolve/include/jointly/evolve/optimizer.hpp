// One interface for every optimiser (the GA, NLopt's, a polish around either): it owns its
// problem by value, advances by steps the caller drives, keeps the champion and one history
// record per generation, and, when it can pause, writes its whole state as JSON for a checkpoint
// (checkpoint.hpp) and continues from it to exactly the result of an uninterrupted run.
//
//   optimizer.start(threads);                      // or restore() from a checkpoint
//   while (!optimizer.finished()) optimizer.step(threads);
//   optimizer.champion();
#pragma once

#include <jointly/evolve/problem.hpp>
#include <jointly/robots/json_input.hpp>

#include <functional>
#include <string>
#include <vector>

namespace jointly {

struct GenerationRecord {
  int generation = 0;
  long evaluations = 0;  // made so far
  double best = 0;       // the champion's fitness
  double mean = 0;       // over the population (an optimiser without one: the champion's)
  Evaluation champion;
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;

  virtual std::string name() const = 0;  // for messages: "GA", "NLopt esch", ...

  // The first population (or whatever comes before the first step), evaluated.
  virtual void start(int threads) = 0;
  virtual bool finished() const = 0;
  // One generation: at least one evaluation unless finished().
  virtual void step(int threads) = 0;

  virtual const Problem& problem() const = 0;
  // The best individual so far, as it was evaluated.
  virtual const Individual& champion() const = 0;
  virtual const std::vector<GenerationRecord>& history() const = 0;
  long evaluations() const { return history().empty() ? 0 : history().back().evaluations; }
  // The most evaluations the run will make (for progress and ETA).
  virtual long budget() const = 0;

  // Called with every history record when it is made, also within a step.
  void on_record(std::function<void(const GenerationRecord&)> observer) { observer_ = std::move(observer); }

  // Whether state_json() between two steps holds all a resumed run needs.
  virtual bool pausable() const { return false; }
  // The checkpoint's format tag and the state itself; restore() validates a state in full (every
  // key, number and count one this optimiser could have reached), else an InputError naming
  // `where` and the key.
  virtual std::string format() const;
  virtual Json state_json() const;
  virtual void restore(const Json& state, const std::string& where);

 protected:
  void recorded(const GenerationRecord& r) const {
    if (observer_) observer_(r);
  }

 private:
  std::function<void(const GenerationRecord&)> observer_;
};

constexpr long long kMaxEpisodes = 1000000000;  // per evaluation, in a checkpoint

// Evaluation state as checkpoints hold it: every metric, every count; `where` names the object.
Json evaluation_state_json(const Evaluation& e);
Evaluation evaluation_from_json(const Json& j, const std::string& where);
Json individual_json(const Individual& i);
// Genes (finite numbers) and evaluation; the number of genes and their bounds are the caller's to check.
Individual individual_from_json(const Json& j, const std::string& where);
Json history_json(const std::vector<GenerationRecord>& history);
std::vector<GenerationRecord> history_from_json(const Json& j, const std::string& where);

}  // namespace jointly
