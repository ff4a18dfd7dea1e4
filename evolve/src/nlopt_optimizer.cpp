#include <jointly/evolve/nlopt_optimizer.hpp>

#include <jointly/core/error.hpp>

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>

namespace jointly {
namespace {

nlopt::algorithm global_algorithm(const std::string& name) {
  if (name == "esch") return nlopt::GN_ESCH;
  if (name == "crs2") return nlopt::GN_CRS2_LM;
  if (name == "isres") return nlopt::GN_ISRES;
  throw InputError("optimizer.algorithm: unknown NLopt algorithm '" + name + "' (esch, crs2, isres)");
}

nlopt::algorithm local_algorithm(const std::string& name) {
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "sbplx") return nlopt::LN_SBPLX;
  throw InputError("optimizer.polish: unknown NLopt polish algorithm '" + name + "' (bobyqa, sbplx)");
}

// What one NLopt run has seen so far. The objective below is its only writer; NLopt calls it
// from the thread that called optimize(), one evaluation after another.
struct Run {
  Run(const Problem& problem, const NloptProgress& progress, long budget, nlopt::opt& opt)
      : problem(problem), progress(progress), budget(budget), opt(opt) {}

  const Problem& problem;
  const NloptProgress& progress;
  long budget;
  nlopt::opt& opt;
  long evaluations = 0;
  bool have_best = false;
  Individual best;
  // Thrown by an evaluation or by the progress callback. NLopt's C++ wrapper would replace it
  // by a generic "nlopt failure", so the objective keeps it, stops NLopt and it is rethrown
  // as it was once optimize() has returned.
  std::exception_ptr error;
};

double objective(unsigned n, const double* x, double* /*grad: derivative-free*/, void* data) {
  Run& run = *static_cast<Run*>(data);
  try {
    if (run.evaluations >= run.budget) {  // the budget is a hard limit, whatever the algorithm does
      run.opt.force_stop();
      return HUGE_VAL;
    }
    Genes genes(x, x + n);
    Evaluation evaluation = run.problem.evaluate(genes);
    ++run.evaluations;
    const double fitness = evaluation.fitness;
    if (!run.have_best || better_fitness(fitness, run.best.evaluation.fitness)) {
      run.best = {std::move(genes), std::move(evaluation)};
      run.have_best = true;
    }
    if (run.progress) run.progress(run.evaluations, run.best);
    return std::isnan(fitness) ? HUGE_VAL : fitness;
  } catch (...) {
    run.error = std::current_exception();
    run.opt.force_stop();
    return HUGE_VAL;
  }
}

Genes clamped(const Problem& problem, const Genes& genes, const char* what) {
  if (genes.size() != problem.dimension())
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(genes.size()) + " genes, the problem has " +
                                std::to_string(problem.dimension()));
  Genes x = genes;
  for (double& g : x) g = std::clamp(g, problem.lower(), problem.upper());
  return x;
}

// Runs `opt` from x on the run's objective, within the problem's bounds and the run's budget;
// returns the best individual it evaluated (or the one the run started with).
Individual optimize(nlopt::opt& opt, Run& run, Genes x) {
  opt.set_lower_bounds(run.problem.lower());
  opt.set_upper_bounds(run.problem.upper());
  opt.set_maxeval(static_cast<int>(std::min<long>(run.budget, 2'000'000'000L)));
  opt.set_min_objective(objective, &run);
  double f = HUGE_VAL;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    // Not a failure: the algorithm cannot make progress any more; keep what it found.
  } catch (const nlopt::forced_stop&) {
    // Our own stop: the budget guard, or an exception kept by the objective (rethrown below).
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    if (run.error) std::rethrow_exception(run.error);
    throw std::runtime_error(std::string("NLopt ") + opt.get_algorithm_name() + ": " + e.what());
  }
  if (run.error) std::rethrow_exception(run.error);
  if (!run.have_best)
    throw std::runtime_error(std::string("NLopt ") + opt.get_algorithm_name() + ": stopped before any evaluation");
  return run.best;
}

// NLopt's generator takes 32 bits; fold the upper half in so that every bit of the seed counts
// (seeds below 2^32 are passed unchanged).
unsigned long nlopt_seed(std::uint64_t seed) { return static_cast<unsigned long>((seed ^ (seed >> 32)) & 0xffffffffULL); }

}  // namespace

Individual nlopt_minimize(const Problem& problem, const NloptSettings& settings, std::uint64_t seed,
                          const Genes& start, const NloptProgress& progress) {
  const nlopt::algorithm algorithm = global_algorithm(settings.algorithm);
  if (settings.evaluations < 1)
    throw InputError("optimizer.evaluations: expected at least 1, got " + std::to_string(settings.evaluations));
  if (settings.population < 0)
    throw InputError("optimizer.population: expected 0 (NLopt's default) or more, got " + std::to_string(settings.population));
  if (algorithm == nlopt::GN_CRS2_LM && settings.population > 0 &&
      static_cast<std::size_t>(settings.population) < problem.dimension() + 1)
    throw InputError("optimizer.population: crs2 needs at least the dimension + 1 = " +
                     std::to_string(problem.dimension() + 1) + " points, got " + std::to_string(settings.population));
  Genes x = clamped(problem, start, "nlopt_minimize: start");
  nlopt::opt opt(algorithm, static_cast<unsigned>(problem.dimension()));
  if (settings.population > 0) opt.set_population(static_cast<unsigned>(settings.population));
  Run run(problem, progress, settings.evaluations, opt);
  nlopt::srand(nlopt_seed(seed));  // NLopt's generator is per thread: concurrent runs do not disturb each other
  return optimize(opt, run, std::move(x));
}

Individual nlopt_polish(const Problem& problem, const Individual& champion, const std::string& algorithm,
                        long evaluations, const NloptProgress& progress) {
  const nlopt::algorithm local = local_algorithm(algorithm);
  if (evaluations <= 0) return champion;
  Genes x = clamped(problem, champion.genes, "nlopt_polish: champion");
  nlopt::opt opt(local, static_cast<unsigned>(problem.dimension()));
  opt.set_initial_step(0.1 * (problem.upper() - problem.lower()));
  Run run(problem, progress, evaluations, opt);
  run.best = champion;  // ties keep the champion
  run.have_best = true;
  nlopt::srand(0);  // BOBYQA and Sbplx draw nothing; seeded anyway so that a run never depends on the time
  return optimize(opt, run, std::move(x));
}

NloptOptimizer::NloptOptimizer(Problem problem, NloptSettings settings, std::uint64_t seed, Genes start, long record_every)
    : problem_(std::move(problem)), settings_(std::move(settings)), seed_(seed), start_(std::move(start)),
      record_every_(std::max(1L, record_every)) {
  global_algorithm(settings_.algorithm);  // a bad name is refused before any work
}

void NloptOptimizer::start(int /*threads: NLopt evaluates one point after another*/) { problem_.draw(0); }

void NloptOptimizer::step(int /*threads*/) {
  auto progress = [this](long evaluations, const Individual& best) {
    if (evaluations % record_every_ != 0 && evaluations != settings_.evaluations) return;
    const double fitness = best.evaluation.fitness;
    history_.push_back({static_cast<int>(history_.size()), evaluations, fitness, fitness, best.evaluation});
    recorded(history_.back());
  };
  champion_ = nlopt_minimize(problem_, settings_, seed_, start_, progress);
  done_ = true;
}

Polished::Polished(std::unique_ptr<Optimizer> inner, std::string algorithm, long evaluations)
    : inner_(std::move(inner)), algorithm_(std::move(algorithm)), evaluations_(evaluations) {
  local_algorithm(algorithm_);  // a bad name is refused before any work
}

void Polished::step(int threads) {
  if (!inner_->finished()) {
    inner_->step(threads);
    return;
  }
  long used = 0;
  champion_ = nlopt_polish(inner_->problem(), inner_->champion(), algorithm_, evaluations_,
                           [&used](long evaluations, const Individual&) { used = evaluations; });
  history_ = inner_->history();
  GenerationRecord r = history_.back();
  r.generation += 1;
  r.evaluations += used;
  r.best = r.mean = champion_.evaluation.fitness;
  r.champion = champion_.evaluation;
  history_.push_back(r);
  polished_ = true;
  recorded(r);
}

}  // namespace jointly
