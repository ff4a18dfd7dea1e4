#include <jointly/evolve/islands.hpp>

#include <algorithm>

namespace jointly {
namespace {

bool fitter(const Individual& a, const Individual& b) { return a.evaluation.fitness < b.evaluation.fitness; }

}  // namespace

std::uint64_t island_seed(std::uint64_t run_seed, int island) {
  if (island == 0) return run_seed;
  std::uint64_t z = run_seed + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(island);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

bool migrates_after(const MigrationSettings& m, int generation) { return m.every > 0 && generation % m.every == 0; }

std::vector<Individual> emigrants(const std::vector<Individual>& sorted, int count) {
  const auto n = std::min(sorted.size(), static_cast<std::size_t>(std::max(count, 0)));
  return {sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n)};
}

int take_migrants(std::vector<Individual>& sorted, std::vector<Individual> arrivals, int count) {
  std::stable_sort(arrivals.begin(), arrivals.end(), fitter);
  const std::size_t taken = std::min({arrivals.size(), sorted.size(), static_cast<std::size_t>(std::max(count, 0))});
  std::move(arrivals.begin(), arrivals.begin() + static_cast<std::ptrdiff_t>(taken),
            sorted.end() - static_cast<std::ptrdiff_t>(taken));
  std::stable_sort(sorted.begin(), sorted.end(), fitter);
  return static_cast<int>(taken);
}

}  // namespace jointly
