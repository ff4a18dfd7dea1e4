// Every URDF of ../shared/reference-robots, end to end: `robot`, `reach` and `compare` on each one
// that loads (as a fixed-base robot: no profile, no soles), and a clear one-line refusal for the
// others (NAO's mimic joints). Skips when the folder is absent.
#include "support/cli_fixture.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

class ReferenceRobots : public testing::CliFixture {};

TEST_F(ReferenceRobots, EveryUrdfRunsEndToEndOrIsRefusedClearly) {
  const fs::path root = fs::path(JOINTLY_SHARED_DIR) / "reference-robots";
  if (!fs::is_directory(root)) GTEST_SKIP() << "no " << root;
  std::vector<fs::path> urdfs;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.path().extension() == ".urdf") urdfs.push_back(entry.path());
  std::sort(urdfs.begin(), urdfs.end());
  int loaded = 0;
  for (const fs::path& urdf : urdfs) {
    SCOPED_TRACE(urdf.string());
    const CliResult shown = run("robot --json --robot " + urdf.string());
    if (urdf.filename() == "nao.urdf") {  // mimic joints (the fingers) stay refused, by name
      expect_rejected("robot --json --robot " + urdf.string(), {"nao.urdf", "mimic", "not supported"});
      continue;
    }
    ASSERT_EQ(shown.status, 0) << shown.err;
    ++loaded;
    const auto robot = nlohmann::json::parse(shown.out);
    EXPECT_GT(robot["total_mass"].get<double>(), 0.0);
    // A target 4.7 cm from where the hand starts: the agents must bring the hand closer.
    const auto& hand = robot["hand"];
    const double start_distance = std::sqrt(0.03 * 0.03 + 0.02 * 0.02 + 0.03 * 0.03);
    const double t[3] = {hand[0].get<double>() - 0.03, hand[1].get<double>() + 0.02, hand[2].get<double>() - 0.03};
    std::ostringstream target, point;
    target.precision(17);
    point.precision(17);
    target << t[0] << " " << t[1] << " " << t[2];
    point << "[" << t[0] << ", " << t[1] << ", " << t[2] << "]";
    const fs::path episode = dir / "episode.json";
    const CliResult reached = run("reach --json --robot " + urdf.string() + " --target " + target.str() + " --out " + episode.string());
    ASSERT_EQ(reached.status, 0) << reached.err;
    const auto summary = nlohmann::json::parse(reached.out);
    EXPECT_LT(summary["final_distance"].get<double>(), start_distance);
    EXPECT_EQ(summary["min_support_margin"].get<double>(), 0.0);  // no soles: no balance objective
    EXPECT_EQ(nlohmann::json::parse(slurp(episode))["trace"].size(), summary["cycles"].get<std::size_t>() + 1);
    // compare: the same target as a scenario, default gains; its table and files.
    const std::string scenario = file("s.json", R"({"name": "near", "targets": [)" + point.str() + "]}");
    const CliResult compared = run("compare default --threads 1 --robot " + urdf.string() + " --scenario " + scenario +
                                   " --out " + (dir / "cmp").string());
    ASSERT_EQ(compared.status, 0) << compared.err;
    const auto table = nlohmann::json::parse(slurp(dir / "cmp.json"));
    ASSERT_EQ(table["rows"].size(), 1u);
    EXPECT_EQ(table["rows"][0]["episodes"], 1);
    EXPECT_TRUE(fs::exists(dir / "cmp.csv"));
  }
  EXPECT_GE(loaded, 1);
}

}  // namespace
}  // namespace jointly
