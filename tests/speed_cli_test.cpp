// Hand speed control from the command line: reach --speed in both modes, the trace's speed
// records, every bad speed option or scenario key refused, and evolve with the speed_error
// fitness end to end.
#include "support/cli_fixture.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <vector>

#include <sstream>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

class SpeedCli : public testing::CliFixture {};

TEST_F(SpeedCli, ReachAtAConstantSpeedRecordsTheSpeedAndTheCoefficients) {
  for (const std::string mode : {"central", "distributed"}) {
    const std::string out = (dir / (mode + ".json")).string();
    const CliResult r = run("reach --target 0.3 -0.45 0.35 --speed 0.1 --speed-mode " + mode + " --json --out " + out);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto summary = nlohmann::json::parse(r.out);
    EXPECT_EQ(summary["outcome"], "reached") << mode;
    EXPECT_EQ(summary["speed"]["mode"], mode);
    EXPECT_EQ(summary["speed_saturated_cycles"], 0) << mode;
    const double rms = summary["speed_rms_error"].get<double>();
    EXPECT_GT(rms, 0.0) << mode;
    EXPECT_LT(rms, 0.01) << mode;  // a tenth of the speed asked for
    const auto trace = nlohmann::json::parse(slurp(out))["trace"];
    // About the path's length over the speed: the start hand is 0.3 to 0.4 m from this target.
    EXPECT_GT(trace.size() * 0.005, 2.5) << mode;
    for (const auto& cycle : trace) {
      EXPECT_EQ(cycle["desired_speed"].get<double>(), 0.1);
      EXPECT_TRUE(cycle.contains("hand_speed"));
      if (mode == "central")
        EXPECT_TRUE(cycle["speed_gain"].is_number());
      else
        EXPECT_EQ(cycle["speed_gains"].size(), 30u);
    }
  }
}

TEST_F(SpeedCli, WithoutSpeedControlTheSummaryHasNoSpeedError) {
  const CliResult r = run("reach --target 0.3 -0.3 0.8 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out).contains("speed_rms_error"));
}

TEST_F(SpeedCli, BadSpeedOptionsAreRejected) {
  const std::string out = (dir / "never.json").string();
  const std::string reach = "reach --target 0.3 -0.3 0.8 --out " + out + " ";
  expect_rejected(reach + "--speed 0", {"--speed", "0"});
  expect_rejected(reach + "--speed -0.1", {"--speed", "-0.1"});
  expect_rejected(reach + "--speed fast", {"--speed", "fast"});
  expect_rejected(reach + "--speed 1e9", {"--speed", "1e9"});
  expect_rejected(reach + "--speed 0.1 --speed-mode sideways", {"--speed-mode", "sideways"});
  expect_rejected(reach + "--speed-profile bell --speed 0.1", {"--speed-profile", "bell"});
  expect_rejected(reach + "--speed-profile minimum_jerk", {"--speed-profile", "--duration"});
  expect_rejected(reach + "--speed-profile minimum_jerk --duration 2 --speed 0.1", {"--speed", "minimum_jerk"});
  expect_rejected(reach + "--duration 2", {"--duration", "minimum_jerk"});
  expect_rejected(reach + "--speed-profile minimum_jerk --duration 0", {"--duration", "0"});
  expect_rejected(reach + "--speed-mode distributed", {"--speed-mode", "--speed"});
  expect_rejected(reach + "--speed-profile constant", {"--speed-profile", "--speed"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(SpeedCli, BadSpeedKeysInAScenarioAreNamed) {
  const std::string out = (dir / "never").string();
  auto rejected = [&](const std::string& speed, const std::vector<std::string>& mentions) {
    const std::string config = file("bad.json", R"({"scenario": {"targets": [[0.3, -0.3, 0.8]], "speed": )" + speed +
                                                    R"(}, "fitness": "speed_error", "population": 2, "generations": 0})");
    expect_rejected("evolve --config " + config + " --out " + out, mentions);
    EXPECT_FALSE(fs::exists(dir / "never" / "alpha.json"));
  };
  rejected(R"({"shape": "bell", "speed": 0.1})", {"bad.json", "scenario.speed.shape", "bell"});
  rejected(R"({"shape": "constant"})", {"bad.json", "scenario.speed", "speed"});
  rejected(R"({"shape": "constant", "speed": -0.1})", {"bad.json", "scenario.speed.speed", "-0.1"});
  rejected(R"({"shape": "constant", "speed": 0.1, "duration": 2})", {"bad.json", "scenario.speed.duration"});
  rejected(R"({"shape": "minimum_jerk", "duration": 0})", {"bad.json", "scenario.speed.duration"});
  rejected(R"({"shape": "constant", "speed": 0.1, "mode": "both"})", {"bad.json", "scenario.speed.mode", "both"});
  rejected(R"({"shape": "constant", "speed": 0.1, "pace": 1})", {"bad.json", "pace"});
  expect_rejected("evolve --out " + out + " --config " +
                      file("nospeed.json", R"({"scenario": {"targets": [[0.3, -0.3, 0.8]]}, "fitness": "speed_error"})"),
                  {"nospeed.json", "fitness", "speed"});
}

TEST_F(SpeedCli, EvolveForTheSpeedErrorEndToEnd) {
  const std::string config = file("speed.json", R"({
    "robot": "hrp2",
    "scenario": {"targets": [[0.3, -0.45, 0.35]], "speed": {"shape": "constant", "speed": 0.2, "mode": "distributed"}},
    "fitness": "speed_error", "population": 4, "generations": 1, "seed": 2})");
  const CliResult r = run("evolve --config " + config + " --out " + (dir / "run").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto alpha = nlohmann::json::parse(slurp(dir / "run" / "alpha.json"));
  EXPECT_EQ(alpha["fitness"]["name"], "speed_error");
  const double fitness = alpha["fitness"]["value"].get<double>();
  EXPECT_GT(fitness, 0.0);
  EXPECT_LT(fitness, 0.05);  // reached, and m/s: far below a miss's 1e8
  EXPECT_EQ(alpha["config"]["scenario"]["speed"]["speed"], 0.2);
  // compare reports the champion's speed error in its JSON and in its CSV's speed_error_mps column.
  const std::string scenario = file("s.json", alpha["config"]["scenario"].dump());
  const CliResult compared = run("compare " + (dir / "run" / "alpha.json").string() + " --scenario " + scenario +
                                 " --out " + (dir / "cmp").string());
  ASSERT_EQ(compared.status, 0) << compared.err;
  const auto table = nlohmann::json::parse(slurp(dir / "cmp.json"));
  EXPECT_EQ(table["rows"][0]["metrics"]["speed_error_mps"].get<double>(), fitness);
  std::istringstream csv(slurp(dir / "cmp.csv"));
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  auto fields = [](const std::string& line) {
    std::vector<std::string> out;
    std::istringstream s(line);
    for (std::string field; std::getline(s, field, ',');) out.push_back(field);
    return out;
  };
  const std::vector<std::string> names = fields(header), values = fields(row);
  const auto column = std::find(names.begin(), names.end(), "speed_error_mps");
  ASSERT_NE(column, names.end()) << header;
  EXPECT_NEAR(std::stod(values.at(static_cast<std::size_t>(column - names.begin()))), fitness, 1e-9 * fitness);
}

}  // namespace
}  // namespace jointly
