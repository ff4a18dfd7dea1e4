// jointly evolve / compare / reach --alpha as a user runs them: reproducible bytes, exact resume,
// alpha.json round trip, and every config error named.
#include "support/cli_fixture.hpp"

#include <jointly/core/controller.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

class Evolve : public testing::CliFixture {
 protected:
  // The smoke preset, inlined so that the test does not depend on the working directory.
  std::string smoke_config(const std::string& extra = "") const {
    return file("smoke.json", R"({
      "robot": "hrp2",
      "scenario": {"targets": [[0.25, -0.15, 0.05], [0.3, -0.3, 0.8]], "max_cycles": 2000},
      "fitness": "energy", "optimizer": {"name": "ga"},
      "population": 8, "generations": 4, "seed": 3, "checkpoint_every": 2)" + extra + "}");
  }
  std::string evolve(const std::string& config, const std::string& out, const std::string& flags = "") const {
    const CliResult r = run("evolve --config " + config + " --out " + (dir / out).string() + " " + flags);
    EXPECT_EQ(r.status, 0) << r.err;
    return slurp(dir / out / "alpha.json");
  }
  // The simulated time of `reach <args> --json` to its end (s).
  double reach_time(const std::string& args) const {
    const CliResult r = run("reach " + args + " --json");
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out)["cycles"].get<int>() * Controller{}.period;
  }
};

TEST_F(Evolve, OneAndTwoThreadsGiveTheSameBytes) {
  const std::string config = smoke_config();
  const std::string one = evolve(config, "one", "--threads 1"), two = evolve(config, "two", "--threads 2");
  ASSERT_FALSE(one.empty());
  EXPECT_EQ(one, two);
  EXPECT_EQ(slurp(dir / "one" / "history.csv"), slurp(dir / "two" / "history.csv"));
}

TEST_F(Evolve, AResumedRunEndsWhereAnUninterruptedOneDoes) {
  const std::string config = smoke_config();
  const std::string whole = evolve(config, "whole");
  const CliResult paused = run("evolve --config " + config + " --out " + (dir / "parts").string() + " --pause-after 1");
  ASSERT_EQ(paused.status, 0) << paused.err;
  EXPECT_FALSE(fs::exists(dir / "parts" / "alpha.json"));
  EXPECT_TRUE(fs::exists(dir / "parts" / "checkpoint.json"));
  EXPECT_EQ(evolve(config, "parts", "--resume --threads 1"), whole);
}

TEST_F(Evolve, ResumingWithAnotherSeedIsRefused) {
  const std::string config = smoke_config();
  ASSERT_EQ(run("evolve --config " + config + " --out " + (dir / "r").string() + " --pause-after 1").status, 0);
  expect_rejected("evolve --config " + config + " --out " + (dir / "r").string() + " --resume --seed 9",
                  {"checkpoint.json", "different config"});
}

TEST_F(Evolve, AlphaJsonRecordsTheRunAndDrivesReach) {
  const auto alpha = nlohmann::json::parse(evolve(smoke_config(), "run"));
  for (const char* key : {"fitness", "metrics", "seed", "config", "gains"}) EXPECT_TRUE(alpha.contains(key)) << key;
  EXPECT_EQ(alpha["gains"].size(), 30u);
  EXPECT_EQ(alpha["fitness"]["name"], "energy");
  EXPECT_FALSE(alpha["config"].contains("threads"));
  // Reload: the floor target's episode under these gains, run by `reach`, is one of the two
  // episodes the champion was scored on; the scores' mean must match the export.
  const std::string alpha_file = (dir / "run" / "alpha.json").string();
  const CliResult floor = run("reach --target 0.25 -0.15 0.05 --max-cycles 2000 --json --alpha " + alpha_file);
  ASSERT_EQ(floor.status, 0) << floor.err;
  EXPECT_EQ(nlohmann::json::parse(floor.out)["outcome"], "reached");
  const CliResult compared = run("compare " + alpha_file + " --scenario " +
                                 file("s.json", R"({"targets": [[0.25, -0.15, 0.05], [0.3, -0.3, 0.8]], "max_cycles": 2000})") +
                                 " --out " + (dir / "cmp.json").string());
  ASSERT_EQ(compared.status, 0) << compared.err;
  const auto table = nlohmann::json::parse(slurp(dir / "cmp.json"));
  EXPECT_EQ(table["rows"][0]["fitness"]["energy"].get<double>(), alpha["fitness"]["value"].get<double>());
  EXPECT_TRUE(fs::exists(dir / "cmp.csv"));
}

TEST_F(Evolve, ChatterAsTheFitness) {
  // The smoke preset's scenario with the chatter metric as the fitness: the default gains are in
  // the first population, so the champion chatters at most as much as they do.
  const std::string scenario = R"({"targets": [[0.25, -0.15, 0.05], [0.3, -0.3, 0.8]], "max_cycles": 2000})";
  const std::string config = file("chatter.json", R"({"robot": "hrp2", "scenario": )" + scenario + R"(,
    "fitness": "chatter", "optimizer": {"name": "ga"}, "population": 8, "generations": 4, "seed": 1})");
  const auto alpha = nlohmann::json::parse(evolve(config, "chatter"));
  EXPECT_EQ(alpha["fitness"]["name"], "chatter");
  ASSERT_EQ(alpha["fitness"]["reached"], 2);
  // Every episode reached, so the fitness is the mean chatter itself.
  EXPECT_EQ(alpha["fitness"]["value"].get<double>(), alpha["metrics"]["chatter"].get<double>());
  const CliResult compared = run("compare default --scenario " + file("s.json", scenario) + " --out " + (dir / "cmp").string());
  ASSERT_EQ(compared.status, 0) << compared.err;
  const auto table = nlohmann::json::parse(slurp(dir / "cmp.json"));
  const double defaults = table["rows"][0]["metrics"]["chatter"].get<double>();
  EXPECT_EQ(table["rows"][0]["fitness"]["chatter"].get<double>(), defaults);
  EXPECT_LE(alpha["fitness"]["value"].get<double>(), defaults);
  EXPECT_GT(defaults, 0.0);  // there was something to improve
  std::istringstream csv(slurp(dir / "cmp.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("fitness_chatter"), std::string::npos) << header;
  EXPECT_NE(header.find("largest_chatter_worst_joint"), std::string::npos) << header;
}

TEST_F(Evolve, NloptWithAPolishGetsTheGasBudget) {
  const std::string config = file("nlopt.json", R"({
    "robot": "hrp2", "scenario": {"targets": [[0.3, -0.3, 0.8]]}, "fitness": "time",
    "optimizer": {"name": "nlopt", "algorithm": "esch", "polish": "sbplx", "polish_evaluations": 5},
    "population": 4, "generations": 2})");
  const auto alpha = nlohmann::json::parse(evolve(config, "nl"));
  EXPECT_EQ(alpha["fitness"]["reached"], 1);
  // The GA's budget: 4 + 2 x (4 - 2 elites) = 8 evaluations, then at most 5 for the polish.
  std::istringstream csv(slurp(dir / "nl" / "history.csv"));
  std::vector<long> evaluations;
  for (std::string line; std::getline(csv, line);)
    if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0])))
      evaluations.push_back(std::stol(line.substr(line.find(',') + 1)));
  ASSERT_GE(evaluations.size(), 2u);
  EXPECT_EQ(evaluations[evaluations.size() - 2], 8);
  EXPECT_LE(evaluations.back(), 8 + 5);
  EXPECT_GT(evaluations.back(), 8);
}

TEST_F(Evolve, CompareDefaultsToTheHeldOutScenario) {
  const CliResult r = run("compare default");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("hrp2-heldout"), std::string::npos) << r.out;
}

TEST_F(Evolve, CompareKeepsTheBodiesApartWhenAskedAsReachDoes) {
  // By the right shin the bodies come near each other: kept apart, they come within 4.7 cm, inside
  // the clearance objective's 6 cm, and the hand takes 509 cycles where the straight reach takes
  // 505. compare's one episode is reach's, either way.
  const std::string scenario = file("near_body.json", R"({"targets": [[0.2, -0.05, 0.1]], "max_cycles": 4000})");
  auto compared = [&](const std::string& self) {
    const std::string out = (dir / ("near_" + self + ".json")).string();
    const CliResult r = run("compare default --scenario " + scenario + " --self-collision " + self + " --out " + out);
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(slurp(out))["rows"][0];
  };
  auto reached_time = [&](const std::string& self) { return reach_time("--target 0.2 -0.05 0.1 --self-collision " + self); };
  const auto on = compared("on"), off = compared("off");
  const double on_time = on["largest_metrics"]["time_s"].get<double>(), off_time = off["largest_metrics"]["time_s"].get<double>();
  EXPECT_NEAR(on_time, reached_time("on"), 1e-9);
  EXPECT_NEAR(off_time, reached_time("off"), 1e-9);
  ASSERT_TRUE(on.contains("min_clearance_m"));
  EXPECT_LT(on["min_clearance_m"].get<double>(), ClearanceOptions{}.influence);
  EXPECT_FALSE(off.contains("min_clearance_m"));  // nothing measured
  EXPECT_NE(on_time, off_time);
  expect_rejected("compare default --scenario " + scenario + " --self-collision maybe", {"--self-collision", "maybe"});
}

TEST_F(Evolve, CompareCountsTheEpisodesWithinTheChatterBoundsAsReachMeasuresThem) {
  // Three targets reached by the default gains, each measured alone by `reach`; bounds set
  // between their worst joints make compare's count the number of episodes below the cut.
  const std::vector<std::string> targets = {"0.3 -0.3 0.8", "0.25 -0.15 0.05", "0.35 -0.35 0.55"};
  std::vector<double> worst;
  std::vector<nlohmann::json> worst_joint;  // its name and reversals
  double mean_largest = 0;
  for (const std::string& t : targets) {
    const CliResult r = run("reach --target " + t + " --max-cycles 2000 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto summary = nlohmann::json::parse(r.out);
    ASSERT_EQ(summary["outcome"], "reached") << t;
    worst.push_back(summary["chatter_worst_joint"].get<double>());
    worst_joint.push_back({summary.at("chatter_worst_joint_name"), summary.at("chatter_worst_joint_reversals")});
    mean_largest = std::max(mean_largest, summary["chatter"].get<double>());
  }
  std::vector<double> sorted = worst;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_LT(sorted[0], sorted[1]);  // the cut below falls between two episodes
  const std::string scenario = file("three.json", R"({"targets": [[0.3, -0.3, 0.8], [0.25, -0.15, 0.05], [0.35, -0.35, 0.55]],
    "max_cycles": 2000})");
  auto within = [&](double mean_bound, double worst_bound) {
    const std::string out = (dir / "bounds.json").string();
    const CliResult r = run("compare default --scenario " + scenario + " --self-collision on --chatter-bounds " +
                            std::to_string(mean_bound) + " " + std::to_string(worst_bound) + " --out " + out);
    EXPECT_EQ(r.status, 0) << r.err;
    const auto table = nlohmann::json::parse(slurp(out));
    EXPECT_EQ(table["chatter_bounds"]["worst_joint"].get<double>(), std::stod(std::to_string(worst_bound)));
    return table["rows"][0]["within_chatter_bounds"].get<int>();
  };
  const double loose_mean = mean_largest + 1, cut = 0.5 * (sorted[0] + sorted[1]);
  EXPECT_EQ(within(loose_mean, cut), 1);
  // Its JSON lists each episode as reach measured it, in the scenario's order.
  const auto episodes = nlohmann::json::parse(slurp(dir / "bounds.json"))["rows"][0]["per_episode"];
  ASSERT_EQ(episodes.size(), targets.size());
  for (std::size_t k = 0; k < targets.size(); ++k) {
    EXPECT_EQ(episodes[k]["outcome"], "reached");
    EXPECT_TRUE(episodes[k]["failed"].empty());
    EXPECT_NEAR(episodes[k]["chatter_worst_joint"].get<double>(), worst[k], 1e-9) << targets[k];
    EXPECT_EQ(nlohmann::json({episodes[k].at("chatter_worst_joint_name"), episodes[k].at("chatter_worst_joint_reversals")}),
              worst_joint[k]) << targets[k];
    EXPECT_EQ(episodes[k]["within_chatter_bounds"].get<bool>(), worst[k] < cut) << targets[k];
  }
  EXPECT_NEAR(episodes[1]["target"][2].get<double>(), 0.05, 1e-12);
  EXPECT_EQ(within(loose_mean, sorted[2] + 1), 3);
  EXPECT_EQ(within(1e-3, sorted[2] + 1), 0);  // every episode turns some joint back: the mean bound counts too
  expect_rejected("compare default --scenario " + scenario + " --chatter-bounds 0.5", {"--chatter-bounds"});
  expect_rejected("compare default --scenario " + scenario + " --chatter-bounds 0 3", {"--chatter-bounds", "0"});
}

TEST_F(Evolve, ConfigErrorsNameTheirKey) {
  const std::string out = (dir / "never").string();
  auto rejected = [&](const std::string& config, const std::vector<std::string>& mentions) {
    expect_rejected("evolve --config " + file("bad.json", config) + " --out " + out, mentions);
    EXPECT_FALSE(fs::exists(dir / "never" / "alpha.json"));
  };
  const std::string scenario = R"("scenario": {"targets": [[0.3, -0.3, 0.8]]})";
  rejected("{", {"bad.json", "JSON"});
  rejected(R"({"fitness": "energy"})", {"bad.json", "scenario", "missing"});
  rejected(R"({)" + scenario + R"(, "fitness": "energy", "populaton": 8})", {"bad.json", "populaton", "unknown key"});
  rejected(R"({)" + scenario + R"(, "fitness": "beauty"})", {"bad.json", "fitness", "beauty"});
  rejected(R"({)" + scenario + R"(, "fitness": "energy", "population": "many"})", {"bad.json", "population", "integer"});
  rejected(R"({)" + scenario + R"(, "fitness": "energy", "optimizer": {"name": "annealing"}})", {"optimizer.name", "annealing"});
  rejected(R"({)" + scenario + R"(, "fitness": "energy", "optimizer": {"name": "ga", "mutation_rate": 2}})",
           {"optimizer.mutation_rate"});
  rejected(R"({)" + scenario + R"(, "fitness": "energy", "optimizer": {"name": "nlopt", "algorithm": "nope"}})",
           {"optimizer.algorithm", "nope"});
  rejected(R"({"scenario": {"targets": [[0.3, "x", 0.8]]}, "fitness": "energy"})", {"scenario.targets[0][1]"});
  rejected(R"({"scenario": {"targets": [[0.3, -0.3, 0.8]], "failure_sets": [["KNEE"]]}, "fitness": "energy"})", {"KNEE"});
  rejected(R"({"scenario": "missing.json", "fitness": "energy"})", {"missing.json"});
  rejected(R"({)" + scenario + R"(, "fitness": "energy", "gene_bounds": [0, -4]})", {"gene_bounds"});
  rejected(R"({)" + scenario + R"(, "fitness": "time", "chatter_bounds": {"mean": 0}})", {"chatter_bounds.mean", "0"});
  rejected(R"({)" + scenario + R"(, "fitness": "time", "chatter_bounds": {"worst_joint": "low"}})",
           {"chatter_bounds.worst_joint"});
  rejected(R"({)" + scenario + R"(, "fitness": "time", "chatter_bounds": {"worst": 3}})", {"chatter_bounds", "worst", "unknown key"});
  rejected(R"({)" + scenario + R"(, "fitness": "time", "support_leg": "sometimes"})", {"support_leg", "sometimes"});
  rejected(R"({)" + scenario + R"(, "fitness": "time", "turn_demand": -0.01})", {"turn_demand", "-0.01"});
  rejected(R"({)" + scenario + R"(, "fitness": "time", "turn_demand": "firm"})", {"turn_demand", "number"});
  rejected(R"({)" + scenario + R"(, "fitness": "time", "self_collision": "yes"})", {"self_collision", "yes"});
  rejected(R"({)" + scenario + R"(, "fitness": "time", "self_collision": true})", {"self_collision"});
}

TEST_F(Evolve, TheSupportLegKeyReachesTheEpisodes) {
  // Towards (0.3, -0.3, 0.8) the paper's support leg leans the body towards the hand and back: with
  // the default gains 9 joints turn once in 0.32 s (0.95 reversals per joint and second), where the
  // waiting leg leaves the reach to the arm and the chest (0.23).
  auto chatter_with = [&](const std::string& leg) {
    const std::string config = file(leg + ".json", R"({
      "robot": "hrp2", "scenario": {"targets": [[0.3, -0.3, 0.8]]}, "fitness": "chatter",
      "population": 2, "generations": 0, "support_leg": ")" + leg + R"("})");
    const auto alpha = nlohmann::json::parse(evolve(config, leg));
    EXPECT_EQ(alpha["fitness"]["reached"], 1) << leg;
    return alpha["fitness"]["value"].get<double>();
  };
  EXPECT_LT(chatter_with("on-stall"), 0.5 * chatter_with("always"));
}

TEST_F(Evolve, TheTurnDemandKeyReachesTheEpisodes) {
  // The same two candidates (same seed) on two targets: turning at once (0, the paper) reads 0.225
  // reversals per joint and second, the profile's 0.05 rad 0.188; no key is the profile's.
  auto chatter_with = [&](const std::string& name, const std::string& key) {
    const std::string config = file(name + ".json", R"({
      "robot": "hrp2", "scenario": {"targets": [[0.3, -0.3, 0.8], [0.2, -0.4, 0.4]]}, "fitness": "chatter",
      "population": 2, "generations": 0)" + key + "}");
    const auto alpha = nlohmann::json::parse(evolve(config, name));
    EXPECT_EQ(alpha["fitness"]["reached"], 2) << name;
    return alpha["fitness"]["value"].get<double>();
  };
  const double profile = chatter_with("profile", "");
  EXPECT_EQ(chatter_with("same", R"(, "turn_demand": 0.05)"), profile);
  EXPECT_GT(chatter_with("at_once", R"(, "turn_demand": 0)"), 1.1 * profile);
}

TEST_F(Evolve, TheSelfCollisionKeyRunsTheEpisodesAsReachDoes) {
  // By the right shin, (0.2, -0.05, 0.1), the bodies come near each other. The run's champion,
  // replayed by reach with the same switch, must take the time the run scored it with; and
  // keeping the bodies apart must run another episode there (measured: 2.545 s, against 2.525 s).
  auto run_and_replay = [&](const std::string& name, const std::string& key, const std::string& reach_switch) {
    const std::string config = file(name + ".json", R"({
      "robot": "hrp2", "scenario": {"targets": [[0.2, -0.05, 0.1]], "max_cycles": 4000}, "fitness": "time",
      "population": 2, "generations": 0)" + key + "}");
    const auto alpha = nlohmann::json::parse(evolve(config, name));
    EXPECT_EQ(alpha["fitness"]["reached"], 1) << name;
    const double replayed = reach_time("--target 0.2 -0.05 0.1 --alpha " + (dir / name / "alpha.json").string() +
                                       " --self-collision " + reach_switch);
    EXPECT_NEAR(alpha["fitness"]["value"].get<double>(), replayed, 1e-9) << name;
    return replayed;
  };
  const double off = run_and_replay("sc_none", "", "off");
  EXPECT_EQ(run_and_replay("sc_off", R"(, "self_collision": "off")", "off"), off);
  EXPECT_NE(run_and_replay("sc_on", R"(, "self_collision": "on")", "on"), off);
}

}  // namespace
}  // namespace jointly
