// The optimisation problem, kept apart from the optimisers and their population (pagmo2's
// problem / algorithm / population split): a fixed-size vector of genes within box bounds and a
// fitness to minimise.
//
// `Problem` is a value that holds any user problem (as pagmo::problem holds a UDP): a type with
//   std::size_t dimension() const; double lower() const; double upper() const;
//   Evaluation evaluate(const Genes&) const;                          thread-safe
// and optionally
//   void evaluate_all(std::vector<Individual>&, int threads) const;   its own batch evaluation
//   bool resamples() const; void draw(long generation);               episodes drawn anew per generation
// An optimiser owns its Problem by value, so a problem carries everything it evaluates with.
#pragma once

#include <jointly/fitness/fitness.hpp>

#include <concepts>
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

namespace jointly {

using Genes = std::vector<double>;

struct Individual {
  Genes genes;
  Evaluation evaluation;
};

template <class P>
concept UserProblem = requires(const P& p, const Genes& genes) {
  { p.dimension() } -> std::convertible_to<std::size_t>;
  { p.lower() } -> std::convertible_to<double>;
  { p.upper() } -> std::convertible_to<double>;
  { p.evaluate(genes) } -> std::same_as<Evaluation>;
};

// Evaluates every individual on `threads` threads (TBB), one task per individual. Each result
// depends only on its individual's genes, so the outcome is the same for any thread count.
template <UserProblem P>
void evaluate_each(const P& problem, std::vector<Individual>& individuals, int threads);

class Problem {
 public:
  template <UserProblem P>
    requires(!std::same_as<P, Problem>)  // a Problem is copied, not wrapped again
  Problem(P problem) : self_(std::make_unique<Held<P>>(std::move(problem))) {}  // NOLINT: a value of any UDP, as pagmo's
  Problem(const Problem& other) : self_(other.self_->clone()) {}
  Problem(Problem&&) noexcept = default;
  Problem& operator=(Problem other) noexcept {
    self_ = std::move(other.self_);
    return *this;
  }

  std::size_t dimension() const { return self_->dimension(); }
  double lower() const { return self_->lower(); }
  double upper() const { return self_->upper(); }
  Evaluation evaluate(const Genes& genes) const { return self_->evaluate(genes); }
  // The problem's own batch evaluation if it has one, else evaluate_each(); the same outcome for
  // any thread count either way.
  void evaluate_all(std::vector<Individual>& individuals, int threads) const { self_->evaluate_all(individuals, threads); }
  // Whether the fitness depends on the generation (episodes drawn anew every generation); then
  // draw(g) makes every later evaluation score generation g's episodes.
  bool resamples() const { return self_->resamples(); }
  void draw(long generation) { self_->draw(generation); }

  // The user problem, when it is a P (pagmo's extract()).
  template <class P>
  const P* extract() const {
    const auto* held = dynamic_cast<const Held<P>*>(self_.get());
    return held ? &held->problem : nullptr;
  }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual std::unique_ptr<Base> clone() const = 0;
    virtual std::size_t dimension() const = 0;
    virtual double lower() const = 0;
    virtual double upper() const = 0;
    virtual Evaluation evaluate(const Genes& genes) const = 0;
    virtual void evaluate_all(std::vector<Individual>& individuals, int threads) const = 0;
    virtual bool resamples() const = 0;
    virtual void draw(long generation) = 0;
  };

  template <class P>
  struct Held final : Base {
    explicit Held(P p) : problem(std::move(p)) {}
    std::unique_ptr<Base> clone() const override { return std::make_unique<Held>(problem); }
    std::size_t dimension() const override { return problem.dimension(); }
    double lower() const override { return problem.lower(); }
    double upper() const override { return problem.upper(); }
    Evaluation evaluate(const Genes& genes) const override { return problem.evaluate(genes); }
    void evaluate_all(std::vector<Individual>& individuals, int threads) const override {
      if constexpr (requires { problem.evaluate_all(individuals, threads); })
        problem.evaluate_all(individuals, threads);
      else
        evaluate_each(problem, individuals, threads);
    }
    bool resamples() const override {
      if constexpr (requires { problem.resamples(); })
        return problem.resamples();
      else
        return false;
    }
    void draw(long generation) override {
      if constexpr (requires { problem.draw(generation); }) problem.draw(generation);
    }
    P problem;
  };

  std::unique_ptr<Base> self_;
};

// Runs fn(k) for k in [0, count) on `threads` threads (TBB), one task per index.
void parallel_for_each_index(std::size_t count, int threads, const std::function<void(std::size_t)>& fn);

template <UserProblem P>
void evaluate_each(const P& problem, std::vector<Individual>& individuals, int threads) {
  parallel_for_each_index(individuals.size(), threads,
                          [&](std::size_t k) { individuals[k].evaluation = problem.evaluate(individuals[k].genes); });
}

// Best (lowest fitness) first; ties keep their order.
void sort_by_fitness(std::vector<Individual>& individuals);
// Whether `fitness` beats `than` for a champion: a NaN never does, and anything beats a NaN.
bool better_fitness(double fitness, double than);

}  // namespace jointly
