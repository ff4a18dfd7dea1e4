// Robust training through `jointly evolve` as a user runs it: a scenario that samples episodes
// anew every generation gives the same alpha.json and history.csv bytes for 1 and 2 threads and
// after a pause and resume; the champion is judged on held-out episodes (alpha.json's heldout,
// history.csv's heldout_fitness); `sample-targets` writes a scenario that evolve reads; every
// bad "sample" block is refused naming its key.
#include "support/cli_fixture.hpp"

#include <nlohmann/json.hpp>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

class Robust : public testing::CliFixture {
 protected:
  std::string config(const std::string& sample, const std::string& extra = "") const {
    return file("robust.json", R"({"robot": "hrp2",
      "scenario": {"targets": [[0.25, -0.15, 0.05]], "max_cycles": 2000, "sample": )" + sample + R"(},
      "fitness": "energy", "optimizer": {"name": "ga"}, "population": 6, "generations": 3, "seed": 4,
      "checkpoint_every": 1, "heldout_every": 2)" + extra + "}");
  }
  std::string good() const {
    return config(R"({"targets": 3, "failures": {"count": [0, 1], "pool": ["RARM_JOINT3", "CHEST_JOINT0"]}})");
  }
  void evolve(const std::string& config, const std::string& out, const std::string& flags = "") const {
    const CliResult r = run("evolve --config " + config + " --out " + (dir / out).string() + " " + flags);
    EXPECT_EQ(r.status, 0) << r.err;
  }
};

TEST_F(Robust, ResampledRunGivesTheSameBytesForAnyThreadsAndAfterResume) {
  const std::string c = good();
  evolve(c, "one", "--threads 1");
  evolve(c, "two", "--threads 2");
  const std::string alpha = slurp(dir / "one" / "alpha.json"), history = slurp(dir / "one" / "history.csv");
  ASSERT_FALSE(alpha.empty());
  EXPECT_EQ(slurp(dir / "two" / "alpha.json"), alpha);
  EXPECT_EQ(slurp(dir / "two" / "history.csv"), history);
  ASSERT_EQ(run("evolve --config " + c + " --out " + (dir / "parts").string() + " --pause-after 1").status, 0);
  EXPECT_FALSE(fs::exists(dir / "parts" / "alpha.json"));
  evolve(c, "parts", "--resume --threads 2");
  EXPECT_EQ(slurp(dir / "parts" / "alpha.json"), alpha);
  EXPECT_EQ(slurp(dir / "parts" / "history.csv"), history);
}

TEST_F(Robust, TheChampionIsJudgedOnHeldOutEpisodes) {
  file("heldout.json", R"({"targets": [[0.3, -0.3, 0.8], [0.2, -0.2, 0.6]]})");
  // The held-out file beside the scenario, named by it: 2 episodes of it, 2 sampled.
  const std::string scenario = file("sampling.json", R"({"targets": [[0.25, -0.15, 0.05]], "max_cycles": 2000,
      "heldout": "heldout.json", "sample": {"targets": 2}})");
  const std::string with_file = file("robust_heldout.json", R"({"robot": "hrp2", "scenario": "sampling.json",
      "fitness": "energy", "population": 6, "generations": 2, "seed": 4, "heldout_every": 1})");
  evolve(with_file, "h");
  const auto alpha = nlohmann::json::parse(slurp(dir / "h" / "alpha.json"));
  ASSERT_TRUE(alpha.contains("heldout"));
  EXPECT_EQ(alpha["heldout"]["episodes"], 4);
  for (const char* key : {"reached", "fitness", "metrics", "largest_metrics", "fitness_by_kind"})
    EXPECT_TRUE(alpha["heldout"].contains(key)) << key;
  // history.csv: a held-out fitness every generation (heldout_every 1), the last the champion's.
  std::istringstream csv(slurp(dir / "h" / "history.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_NE(line.find(",heldout_fitness"), std::string::npos) << line;
  std::string last;
  int rows = 0;
  while (std::getline(csv, line)) last = line, ++rows;
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(std::stod(last.substr(last.rfind(',') + 1)), alpha["heldout"]["fitness"].get<double>());

  // `compare --heldout-seed` meets the same episodes: the champion scores there what the run's
  // judge gave it, bit for bit; without held-out episodes in the scenario the option is refused.
  const std::string out = (dir / "judged").string();
  const CliResult compared = run("compare " + (dir / "h" / "alpha.json").string() + " default --scenario " + scenario +
                                 " --heldout-seed 4 --out " + out);
  ASSERT_EQ(compared.status, 0) << compared.err;
  const auto champion = nlohmann::json::parse(slurp(out + ".json"))["rows"][0];
  EXPECT_EQ(champion["episodes"], 4);
  EXPECT_EQ(champion["reached"], alpha["heldout"]["reached"]);
  EXPECT_EQ(champion["fitness"]["energy"].get<double>(), alpha["heldout"]["fitness"].get<double>());
  const std::string plain = file("plain.json", R"({"targets": [[0.25, -0.15, 0.05]]})");
  expect_rejected("compare default --scenario " + plain + " --heldout-seed 4", {"--heldout-seed", "no held-out episodes"});
}

TEST_F(Robust, SampleTargetsWritesAScenarioEvolveReads) {
  const std::string out = (dir / "sampled.json").string();
  const CliResult r = run("sample-targets --n 4 --seed 9 --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto scenario = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(scenario["targets"].size(), 4u);
  const CliResult again = run("sample-targets --n 4 --seed 9");
  EXPECT_EQ(nlohmann::json::parse(again.out), scenario);
  const CliResult compared = run("compare default --scenario " + out);
  EXPECT_EQ(compared.status, 0) << compared.err;
}

// --paths: the same draws, grouped into polylines (the first path runs through the first three
// targets of the same seed), which compare reads as tasks.
TEST_F(Robust, SampleTargetsWritesPathsThroughTheSampledPoints) {
  const std::string out = (dir / "paths.json").string();
  const CliResult r = run("sample-targets --n 2 --paths 3 --spacing 0.04 --seed 9 --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto scenario = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(scenario["tasks"].size(), 2u);
  EXPECT_FALSE(scenario.contains("targets"));
  const auto targets = nlohmann::json::parse(run("sample-targets --n 6 --seed 9").out)["targets"];
  for (int k = 0; k < 6; ++k) EXPECT_EQ(scenario["tasks"][k / 3]["curve"]["polyline"][k % 3], targets[k]) << k;
  EXPECT_EQ(scenario["tasks"][0]["curve"]["spacing"].get<double>(), 0.04);
  const CliResult compared = run("compare default --scenario " + out);
  EXPECT_EQ(compared.status, 0) << compared.err;
  expect_rejected("sample-targets --paths 1", {"--paths"});
  expect_rejected("sample-targets --paths 3 --spacing 0", {"--spacing"});
}

TEST_F(Robust, BadSampleBlocksAreNamed) {
  const std::string out = (dir / "never").string();
  auto rejected = [&](const std::string& sample, const std::vector<std::string>& mentions) {
    expect_rejected("evolve --config " + config(sample) + " --out " + out, mentions);
    EXPECT_FALSE(fs::exists(dir / "never" / "alpha.json"));
  };
  rejected(R"({"targets": 0})", {"robust.json", "sample.targets"});
  rejected(R"({"targets": 2, "failures": {"count": [2, 1]}})", {"sample.failures.count[1]"});
  rejected(R"({"targets": 2, "failures": {"count": [0, 3], "pool": ["RARM_JOINT3", "CHEST_JOINT0"]}})",
           {"sample.failures.count", "pool of 2"});
  rejected(R"({"targets": 2, "failures": {"pool": ["KNEE"]}})", {"sample.failures.pool", "KNEE"});
  rejected(R"({"targets": 2, "resample": "sometimes"})", {"sample.resample", "sometimes"});
  rejected(R"({"targets": 2, "box": [[0, 0, 0], [0, 1, 1]]})", {"sample.box"});
  expect_rejected("sample-targets --n 0", {"--n"});
}

}  // namespace
}  // namespace jointly
