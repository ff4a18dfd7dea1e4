#include <jointly/evolve/islands.hpp>

#include <jointly/core/error.hpp>
#include <jointly/robots/json_input.hpp>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace jointly {
std::uint64_t island_seed(std::uint64_t run_seed, int island) {
  if (island == 0) return run_seed;
  std::uint64_t z = run_seed + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(island);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

bool migrates_after(const MigrationSettings& m, int generation) {
  return m.every > 0 && generation > 0 && generation % m.every == 0;
}

std::vector<Individual> emigrants(const std::vector<Individual>& sorted, int count) {
  const auto n = std::min(sorted.size(), static_cast<std::size_t>(std::max(count, 0)));
  return {sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n)};
}

int take_migrants(std::vector<Individual>& sorted, std::vector<Individual> arrivals, int count) {
  sort_by_fitness(arrivals);
  const std::size_t taken = std::min({arrivals.size(), sorted.size(), static_cast<std::size_t>(std::max(count, 0))});
  std::move(arrivals.begin(), arrivals.begin() + static_cast<std::ptrdiff_t>(taken),
            sorted.end() - static_cast<std::ptrdiff_t>(taken));
  sort_by_fitness(sorted);
  return static_cast<int>(taken);
}

namespace {

Json migrations_json(const std::vector<MigrationRecord>& migrations) {
  Json j = Json::array();
  for (const MigrationRecord& m : migrations) j.push_back({m.generation, m.in, m.out});
  return j;
}

std::vector<MigrationRecord> migrations_from_json(const Json& j, const std::string& where) {
  std::vector<MigrationRecord> records;
  const Json& list = array(j, where, "[generation, in, out] records");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string at = key_path(where, "[" + std::to_string(k) + "]");
    const Json& r = array(list[k], at, "three integers");
    if (r.size() != 3) throw InputError(at + ": expected [generation, in, out]");
    auto integer = [&](std::size_t i) {
      return static_cast<int>(integer_within(r[i], at + "[" + std::to_string(i) + "]", 0, std::numeric_limits<int>::max()));
    };
    records.push_back({integer(0), integer(1), integer(2)});
  }
  return records;
}

// A message between islands of one run: written and read by the same build, so a malformed one
// is a defect, not an input error.
std::vector<Individual> migrants_from_text(const std::string& text, const Problem& problem, int generation) {
  const Json j = Json::parse(text);
  if (j.at("generation").get<int>() != generation) throw std::logic_error("islands out of step");
  std::vector<Individual> migrants;
  for (const Json& m : j.at("migrants")) {
    migrants.push_back(individual_from_json(m, "migrant"));
    if (migrants.back().genes.size() != problem.dimension()) throw std::logic_error("a migrant of another problem");
  }
  return migrants;
}

}  // namespace

Island::Island(Ga ga, const IslandNetwork& network, MigrationSettings migration)
    : ga_(std::move(ga)), network_(network), migration_(migration) {
  // Islands exchange at generation barriers, so they must all stop at the same generation.
  if (ga_.settings().stall_generations != 0)
    throw InputError("--islands: optimizer.stall_generations must be 0 (the islands stop together)");
}

void Island::start(int threads) {
  ga_.start(threads);
  recorded(ga_.history().back());
}

// The migration that follows a generation is made at the start of the next step, not at the end of
// its own: the state between two steps (what a checkpoint saves) is then the GA's as its last
// history row recorded it, and a resumed run makes the migration the paused one still owed, with
// the same population, so on every island it sends and takes in what an uninterrupted run does.
// The last generation has no next step, so no migration follows it.
void Island::step(int threads) {
  if (migrates_after(migration_, ga_.history().back().generation)) migrate();
  ga_.step(threads);
  recorded(ga_.history().back());
}

void Island::migrate() {
  const int generation = ga_.history().back().generation;
  Json message = {{"generation", generation}, {"migrants", Json::array()}};
  for (const Individual& i : emigrants(ga_.state().population, migration_.count)) message["migrants"].push_back(individual_json(i));
  std::vector<Individual> arrivals;
  for (const std::string& text : network_.exchange(message.dump(), migration_.topology)) {
    std::vector<Individual> from_one = migrants_from_text(text, ga_.problem(), generation);
    arrivals.insert(arrivals.end(), std::make_move_iterator(from_one.begin()), std::make_move_iterator(from_one.end()));
  }
  const int sent = static_cast<int>(message["migrants"].size() *
                                    migration_destinations(migration_.topology, network_.rank(), network_.size()).size());
  migrations_.push_back({generation, ga_.immigrate(std::move(arrivals), migration_.count), sent});
}

Json Island::state_json() const {
  return {{"island", network_.rank()}, {"islands", network_.size()}, {"migrations", migrations_json(migrations_)},
          {"ga", ga_.state_json()}};
}

void Island::restore(const Json& state, const std::string& where) {
  require_object(state, where, {"island", "islands", "migrations", "ga"});
  const auto islands = integer_within(required(state, "islands", where), key_path(where, "islands"), 1, std::numeric_limits<int>::max());
  if (islands != network_.size())
    throw InputError(key_path(where, "islands") + ": the checkpoint is of a run on " + std::to_string(islands) +
                     " islands, this one has " + std::to_string(network_.size()) + " (resume under mpirun -n " +
                     std::to_string(islands) + ")");
  const auto island = integer_within(required(state, "island", where), key_path(where, "island"), 0, islands - 1);
  if (island != network_.rank())
    throw InputError(key_path(where, "island") + ": the checkpoint of island " + std::to_string(island) +
                     ", read by island " + std::to_string(network_.rank()));
  const std::string migrations_where = key_path(where, "migrations");
  std::vector<MigrationRecord> migrations = migrations_from_json(required(state, "migrations", where), migrations_where);
  ga_.restore(required(state, "ga", where), key_path(where, "ga"));
  // Between two steps the island has made the migration after every earlier generation the
  // settings name, and not yet the one after its own generation (the next step makes it).
  std::string expected, got;
  for (int g = 1; g < ga_.history().back().generation; ++g)
    if (migrates_after(migration_, g)) expected += (expected.empty() ? "" : ", ") + std::to_string(g);
  for (const MigrationRecord& m : migrations) got += (got.empty() ? "" : ", ") + std::to_string(m.generation);
  if (got != expected)
    throw InputError(migrations_where + ": expected migrations after generations [" + expected + "], got [" + got + "]");
  migrations_ = std::move(migrations);
}

std::vector<IslandReport> gather_reports(const IslandNetwork& network, const Optimizer& optimizer,
                                         const std::vector<MigrationRecord>& migrations) {
  const Json mine = {{"champion", individual_json(optimizer.champion())},
                     {"history", history_json(optimizer.history())},
                     {"migrations", migrations_json(migrations)}};
  std::vector<IslandReport> reports;
  for (const std::string& text : network.gather(mine.dump())) {
    const Json j = Json::parse(text);
    reports.push_back({individual_from_json(j.at("champion"), "champion"), history_from_json(j.at("history"), "history"),
                       migrations_from_json(j.at("migrations"), "migrations")});
  }
  return reports;
}

std::size_t best_island(const std::vector<IslandReport>& reports) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < reports.size(); ++k)
    if (reports[k].champion.evaluation.fitness < reports[best].champion.evaluation.fitness) best = k;
  return best;
}

}  // namespace jointly
