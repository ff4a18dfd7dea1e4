// jointly study as a user runs it: a 2 x 2 grid end to end, resume after an interruption, and bad
// study configs refused in one line with nothing written.
#include "support/cli_fixture.hpp"

#include <nlohmann/json.hpp>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

// The run's base: the smoke scenario, a small GA.
constexpr const char* kBase = R"({"robot": "hrp2",
    "scenario": {"targets": [[0.25, -0.15, 0.05], [0.3, -0.3, 0.8]], "max_cycles": 2000},
    "population": 6, "generations": 4, "checkpoint_every": 2, "heldout_every": 2})";
constexpr const char* kHeldout = R"({"targets": [[0.3, -0.1, 0.6]], "max_cycles": 2000})";

class Study : public testing::CliFixture {
 protected:
  void SetUp() override {
    CliFixture::SetUp();
    file("heldout.json", kHeldout);
  }
  std::string study_config(const std::string& body) const { return file("study.json", body); }
  std::string tiny_study() const {
    return study_config(std::string(R"({"base": )") + kBase + R"(, "fitness": ["time", "energy"],
      "optimizers": [{"name": "ga"}], "seeds": [1, 2], "heldout": "heldout.json"})");
  }
  CliResult study(const std::string& out, const std::string& flags = "") const {
    return run("study --config " + tiny_study() + " --out " + (dir / out).string() + " " + flags);
  }
  // The config of one of the tiny study's runs, as `evolve` reads it.
  std::string run_config(const std::string& fitness, int seed) const {
    nlohmann::json c = nlohmann::json::parse(kBase);
    c["scenario"]["heldout"] = "heldout.json";
    c["fitness"] = fitness;
    c["optimizer"] = {{"name", "ga"}};
    c["seed"] = seed;
    return file("run-" + fitness + std::to_string(seed) + ".json", c.dump());
  }
  // runs.csv without its last column (wall time, the one column that differs between invocations).
  static std::string without_wall_time(const std::string& csv) {
    std::istringstream in(csv);
    std::string kept;
    for (std::string line; std::getline(in, line);) kept += line.substr(0, line.rfind(',')) + "\n";
    return kept;
  }
};

TEST_F(Study, RunsTheGridAsEvolveWouldAndSummarisesIt) {
  const CliResult r = study("s", "--threads 2");
  ASSERT_EQ(r.status, 0) << r.err;
  // Each run is the run `evolve` makes of the same config and seed, byte for byte.
  const CliResult evolved = run("evolve --config " + run_config("energy", 2) + " --out " + (dir / "evolved").string());
  ASSERT_EQ(evolved.status, 0) << evolved.err;
  EXPECT_EQ(slurp(dir / "s" / "energy-ga" / "seed-2" / "alpha.json"), slurp(dir / "evolved" / "alpha.json"));
  EXPECT_EQ(slurp(dir / "s" / "energy-ga" / "seed-2" / "history.csv"), slurp(dir / "evolved" / "history.csv"));

  const std::vector<std::string> rows = lines(slurp(dir / "s" / "runs.csv"));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[1].rfind("time-ga,time,ga,1,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[4].rfind("energy-ga,energy,ga,2,", 0), 0u) << rows[4];
  // A group of two runs: its median is the mean of the two, its quartiles a quarter of the way in.
  auto energy_of = [&](int seed) {
    const auto alpha = nlohmann::json::parse(slurp(dir / "s" / "energy-ga" / ("seed-" + std::to_string(seed)) / "alpha.json"));
    return alpha["heldout"]["metrics"]["energy_J"].get<double>();
  };
  const double e1 = energy_of(1), e2 = energy_of(2);
  bool found = false;
  for (const std::string& line : lines(slurp(dir / "s" / "summary.csv")))
    if (line.rfind("energy-ga,heldout_energy_J,2,", 0) == 0) {
      found = true;
      std::istringstream fields(line.substr(std::string("energy-ga,heldout_energy_J,2,").size()));
      double median = 0, q1 = 0, q3 = 0;
      char comma = 0;
      fields >> median >> comma >> q1 >> comma >> q3;
      EXPECT_DOUBLE_EQ(median, (e1 + e2) / 2);
      EXPECT_DOUBLE_EQ(q1, std::min(e1, e2) + 0.25 * std::abs(e1 - e2));
      EXPECT_DOUBLE_EQ(q3, std::min(e1, e2) + 0.75 * std::abs(e1 - e2));
    }
  EXPECT_TRUE(found);
  // Two groups of two: one pair per metric, each tested exactly unless values tie.
  const std::vector<std::string> tests = lines(slurp(dir / "s" / "mann_whitney.csv"));
  ASSERT_GT(tests.size(), 1u);
  EXPECT_NE(tests[1].find(",time-ga,energy-ga,2,2,"), std::string::npos) << tests[1];
  EXPECT_NE(r.out.find("| heldout_energy_J |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("time-ga vs energy-ga"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("runs done"), std::string::npos) << r.err;  // the progress line
}

TEST_F(Study, AScenarioReplacesTheBasesForEveryRun) {
  file("one_target.json", R"({"targets": [[0.3, -0.1, 0.6]], "max_cycles": 2000})");
  const std::string config = study_config(std::string(R"({"base": )") + kBase + R"(, "fitness": ["energy"],
      "seeds": [1], "scenario": "one_target.json"})");
  const CliResult r = run("study --config " + config + " --out " + (dir / "s").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto alpha = nlohmann::json::parse(slurp(dir / "s" / "energy-ga" / "seed-1" / "alpha.json"));
  EXPECT_EQ(alpha["config"]["scenario"]["targets"], nlohmann::json::parse("[[0.3, -0.1, 0.6]]")) << alpha["config"];
}

TEST_F(Study, ResumeSkipsFinishedRunsAndEndsWithTheSameResults) {
  ASSERT_EQ(study("whole", "--threads 1").status, 0);
  // An interrupted study: time-ga seed 1 finished (its wall time marked, to see that it is not run
  // again), energy-ga seed 1 finished, energy-ga seed 2 paused after one generation, time-ga
  // seed 2 never started.
  fs::copy(dir / "whole", dir / "parts", fs::copy_options::recursive);
  file("parts/time-ga/seed-1/wall_time_s.txt", "12345\n");
  fs::remove_all(dir / "parts" / "time-ga" / "seed-2");
  fs::remove_all(dir / "parts" / "energy-ga" / "seed-2");
  for (const char* f : {"runs.csv", "summary.csv", "mann_whitney.csv"}) fs::remove(dir / "parts" / f);
  const CliResult paused = run("evolve --config " + run_config("energy", 2) + " --out " +
                               (dir / "parts" / "energy-ga" / "seed-2").string() + " --pause-after 1");
  ASSERT_EQ(paused.status, 0) << paused.err;
  ASSERT_FALSE(fs::exists(dir / "parts" / "energy-ga" / "seed-2" / "alpha.json"));

  const CliResult resumed = study("parts", "--resume --threads 2");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("2 of 4 runs finished before, skipped"), std::string::npos) << resumed.err;
  const std::string whole = slurp(dir / "whole" / "runs.csv"), parts = slurp(dir / "parts" / "runs.csv");
  EXPECT_EQ(without_wall_time(parts), without_wall_time(whole));
  EXPECT_NE(parts.find("time-ga,time,ga,1,"), std::string::npos);
  EXPECT_EQ(lines(parts)[1].substr(lines(parts)[1].rfind(',') + 1), "12345");  // not run again
  EXPECT_EQ(slurp(dir / "parts" / "summary.csv"), slurp(dir / "whole" / "summary.csv"));
  EXPECT_EQ(slurp(dir / "parts" / "mann_whitney.csv"), slurp(dir / "whole" / "mann_whitney.csv"));
  EXPECT_EQ(slurp(dir / "parts" / "energy-ga" / "seed-2" / "alpha.json"), slurp(dir / "whole" / "energy-ga" / "seed-2" / "alpha.json"));
}

TEST_F(Study, ResumeRefusesARunOfAnotherConfig) {
  ASSERT_EQ(study("s").status, 0);
  study_config(std::string(R"({"base": )") + kBase + R"(, "fitness": ["time", "energy"], "seeds": [1, 2]})");
  expect_rejected("study --config " + (dir / "study.json").string() + " --out " + (dir / "s").string() + " --resume",
                  {"seed-1/alpha.json", "another config"});
}

TEST_F(Study, BadConfigsAreNamedAndWriteNothing) {
  const fs::path out = dir / "never";
  auto rejected = [&](const std::string& body, const std::vector<std::string>& mentions) {
    expect_rejected("study --config " + study_config(body) + " --out " + out.string(), mentions);
    EXPECT_FALSE(fs::exists(out)) << body;
  };
  const std::string base = std::string(R"({"base": )") + kBase + ", ";
  rejected(base + R"("fitness": ["time"], "seeds": [1], "seed": 3})", {"study.json", "seed", "unknown key"});
  rejected(base + R"("fitness": ["time", "speedy"], "seeds": [1]})", {"study.json", "fitness[1]", "speedy"});
  rejected(base + R"("fitness": "time", "seeds": [1]})", {"study.json", "fitness"});
  rejected(base + R"("fitness": [], "seeds": [1]})", {"study.json", "fitness", "empty"});
  rejected(base + R"("fitness": ["time"], "optimizers": [{"name": "cmaes"}], "seeds": [1]})",
           {"study.json", "optimizers[0].name", "cmaes"});
  rejected(base + R"("fitness": ["time"], "optimizers": [{"name": "ga"}, {"name": "ga", "elites": 1}], "seeds": [1]})",
           {"study.json", "optimizers[1]", "label"});
  rejected(base + R"("fitness": ["time"], "seeds": []})", {"study.json", "seeds", "empty"});
  rejected(base + R"("fitness": ["time"], "seeds": [1, "2"]})", {"study.json", "seeds[1]"});
  rejected(base + R"("fitness": ["time"], "seeds": [4, 4]})", {"study.json", "seeds[1]", "twice"});
  rejected(base + R"("fitness": ["time"], "seeds": [1], "heldout": "missing.json"})", {"missing.json"});
  rejected(R"({"base": {"robot": "hrp2", "scenario": {"targets": [[0.3, -0.3, 0.8]]}, "populaton": 4},
               "fitness": ["time"], "seeds": [1]})", {"study.json", "base.populaton", "unknown key"});
  rejected(R"({"base": "absent.json", "fitness": ["time"], "seeds": [1]})", {"absent.json"});
}

TEST_F(Study, HelpNamesItsOptions) {
  const CliResult all = run("--help");
  EXPECT_NE(all.out.find("study"), std::string::npos) << all.out;
  const CliResult r = run("study --help");
  EXPECT_EQ(r.status, 0);
  for (const char* option : {"--config", "--threads", "--out", "--resume"}) EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

}  // namespace
}  // namespace jointly
