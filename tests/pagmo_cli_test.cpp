// `jointly evolve` with pagmo2's algorithms and with several objectives, as a user runs it: the
// GA's budget, the same bytes on 1 and 2 threads, a Pareto front whose members load in `reach`
// and `compare`, and every bad input named on one line.
#include "support/cli_fixture.hpp"

#include <nlohmann/json.hpp>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using nlohmann::json;

constexpr const char* kScenario = R"({"targets": [[0.25, -0.15, 0.05], [0.3, -0.3, 0.8]], "max_cycles": 2000})";

class Pagmo : public testing::CliFixture {
 protected:
  // The smoke preset with another fitness and optimiser.
  std::string config(const std::string& fitness_and_optimizer, int population = 8) const {
    return file("run.json", std::string(R"({"robot": "hrp2", "scenario": )") + kScenario + ", " + fitness_and_optimizer +
                                R"(, "population": )" + std::to_string(population) + R"(, "generations": 4, "seed": 3})");
  }
  CliResult evolve(const std::string& config_file, const std::string& out, const std::string& flags = "") const {
    return run("evolve --config " + config_file + " --out " + (dir / out).string() + " " + flags);
  }
};

// The last row's evaluations in history.csv.
long evaluations_made(const std::string& history) {
  const std::string last = history.substr(history.rfind('\n', history.size() - 2) + 1);
  const std::size_t comma = last.find(',');
  return std::stol(last.substr(comma + 1, last.find(',', comma + 1) - comma - 1));
}

TEST_F(Pagmo, CmaesGetsTheGasBudgetAndTheSameBytesOnOneAndTwoThreads) {
  const std::string c = config(R"("fitness": "energy", "optimizer": {"name": "pagmo", "algorithm": "cmaes"})");
  ASSERT_EQ(evolve(c, "one", "--threads 1").status, 0);
  const CliResult two = evolve(c, "two", "--threads 2");
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_EQ(slurp(dir / "one" / "alpha.json"), slurp(dir / "two" / "alpha.json"));
  EXPECT_EQ(slurp(dir / "one" / "history.csv"), slurp(dir / "two" / "history.csv"));
  EXPECT_EQ(evaluations_made(slurp(dir / "one" / "history.csv")), 8 + 4 * (8 - 2));  // the GA's budget
  EXPECT_FALSE(fs::exists(dir / "one" / "checkpoint.json"));
  const json alpha = json::parse(slurp(dir / "one" / "alpha.json"));
  EXPECT_EQ(alpha["config"]["optimizer"]["algorithm"], "cmaes");
  // Never worse than the default gains, which are in its first population: as genes (log10 of
  // the gains), whose round trip moves a gain by an ulp, and an episode's energy follows such a
  // change by up to about 1e-5 of itself (a joint's step turning a cycle earlier or later).
  const CliResult defaults = run("compare default --scenario " + file("s.json", kScenario) + " --out " + (dir / "d.json").string());
  ASSERT_EQ(defaults.status, 0) << defaults.err;
  const double default_energy = json::parse(slurp(dir / "d.json"))["rows"][0]["fitness"]["energy"].get<double>();
  EXPECT_LE(alpha["fitness"]["value"].get<double>(), default_energy * (1 + 1e-4));
}

TEST_F(Pagmo, AFrontOfTimeAndEnergy) {
  const CliResult r = evolve(config(R"("fitness": ["time", "energy"])"), "front");
  ASSERT_EQ(r.status, 0) << r.err;
  const json front = json::parse(slurp(dir / "front" / "front.json"));
  EXPECT_EQ(front["objectives"], json::array({"time", "energy"}));
  const json& members = front["members"];
  ASSERT_GE(members.size(), 1u);
  // Each member's objectives are its recorded fitness under each kind, and no member dominates another.
  std::vector<std::pair<double, double>> points;
  for (const json& m : members) {
    points.push_back({m["train"]["fitness_by_kind"]["time"].get<double>(), m["train"]["fitness_by_kind"]["energy"].get<double>()});
    EXPECT_EQ(m["objectives"][0].get<double>(), points.back().first);
    EXPECT_EQ(m["objectives"][1].get<double>(), points.back().second);
    EXPECT_EQ(m["gains"].size(), 30u);
  }
  for (const auto& a : points)
    for (const auto& b : points) EXPECT_FALSE(a.first <= b.first && a.second <= b.second && a != b);
  const std::string csv = slurp(dir / "front" / "front.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), members.size() + 1);
  EXPECT_TRUE(fs::exists(dir / "front" / "alpha.json"));
  EXPECT_GE(front["hypervolume"]["train"]["value"].get<double>(), 0.0);

  // The last member (the least energy) in compare gives back its recorded metrics, and in reach its
  // floor-target episode, one of the two it was scored on.
  const std::size_t last = members.size() - 1;
  const std::string member = (dir / "front" / "front.json").string() + "#" + std::to_string(last);
  const CliResult compared = run("compare " + member + " --scenario " + file("s.json", kScenario) + " --out " + (dir / "c.json").string());
  ASSERT_EQ(compared.status, 0) << compared.err;
  const json row = json::parse(slurp(dir / "c.json"))["rows"][0];
  EXPECT_EQ(row["fitness"]["energy"].get<double>(), points[last].second);
  EXPECT_EQ(row["fitness"]["time"].get<double>(), points[last].first);
  const CliResult reached = run("reach --target 0.25 -0.15 0.05 --max-cycles 2000 --json --alpha " + member);
  ASSERT_EQ(reached.status, 0) << reached.err;
  EXPECT_TRUE(json::parse(reached.out).contains("outcome"));
  expect_rejected("reach --target 0.25 -0.15 0.05 --alpha " + (dir / "front" / "front.json").string() + "#" +
                      std::to_string(members.size()),
                  {"front.json#" + std::to_string(members.size()), "no member"});
}

TEST_F(Pagmo, BadInputIsNamedOnOneLine) {
  auto rejected = [&](const std::string& fitness_and_optimizer, const std::vector<std::string>& mentions, int population = 8) {
    expect_rejected("evolve --config " + config(fitness_and_optimizer, population) + " --out " + (dir / "never").string(), mentions);
    EXPECT_FALSE(fs::exists(dir / "never" / "alpha.json"));
  };
  rejected(R"("fitness": "energy", "optimizer": {"name": "pagmo", "algorithm": "annealing"})",
           {"run.json", "optimizer.algorithm", "annealing"});
  rejected(R"("fitness": "energy", "optimizer": {"name": "pagmo"})", {"run.json", "optimizer", "algorithm"});
  rejected(R"("fitness": "energy", "optimizer": {"name": "pagmo", "algorithm": "sade"})", {"run.json", "population", "sade"}, 6);
  rejected(R"("fitness": ["time", "beauty"])", {"run.json", "fitness[1]", "beauty"});
  rejected(R"("fitness": ["time"])", {"run.json", "fitness", "two or three"});
  rejected(R"("fitness": ["time", "energy", "distance", "chatter"])", {"run.json", "fitness", "two or three"});
  rejected(R"("fitness": ["time", "time"])", {"run.json", "fitness[1]", "twice"});
  rejected(R"("fitness": ["time", "energy"], "optimizer": {"name": "ga"})", {"run.json", "optimizer.name", "nsga2"});
  rejected(R"("fitness": ["time", "energy"], "optimizer": {"name": "pagmo", "algorithm": "cmaes"})",
           {"run.json", "optimizer.algorithm", "nsga2"});
  rejected(R"("fitness": "time", "optimizer": {"name": "pagmo", "algorithm": "nsga2"})", {"run.json", "optimizer.algorithm", "several"});
  rejected(R"("fitness": ["time", "energy"])", {"run.json", "population", "nsga2"}, 10);
  expect_rejected("evolve --pause-after 1 --config " + config(R"("fitness": "energy", "optimizer": {"name": "pagmo", "algorithm": "de"})") +
                      " --out " + (dir / "never").string(),
                  {"--pause-after", "GA"});
}

}  // namespace
}  // namespace jointly
