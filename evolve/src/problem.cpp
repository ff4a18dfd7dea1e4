#include <jointly/evolve/problem.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

namespace jointly {

void parallel_for_each_index(std::size_t count, int threads, const std::function<void(std::size_t)>& fn) {
  tbb::task_arena arena(std::max(1, threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t k = range.begin(); k != range.end(); ++k) fn(k);
                      },
                      tbb::simple_partitioner());
  });
}

bool better_fitness(double fitness, double than) { return !std::isnan(fitness) && (std::isnan(than) || fitness < than); }

void sort_by_fitness(std::vector<Individual>& individuals) {
  std::stable_sort(individuals.begin(), individuals.end(), [](const Individual& a, const Individual& b) {
    return a.evaluation.fitness < b.evaluation.fitness;
  });
}

}  // namespace jointly
