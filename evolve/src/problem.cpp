#include <jointly/evolve/problem.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>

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

std::size_t best_index(const std::vector<Individual>& individuals) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < individuals.size(); ++k)
    if (individuals[k].evaluation.fitness < individuals[best].evaluation.fitness) best = k;
  return best;
}

}  // namespace jointly
