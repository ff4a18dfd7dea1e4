// The jointly command line, run as a user would: outputs on good input, and on bad input one line
// naming the problem, exit status 2 and no output file left behind.
#include <jointly/robots/builtin.hpp>
#include <jointly/robots/urdf.hpp>

#include "support/cli_fixture.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

class Cli : public testing::CliFixture {};

TEST_F(Cli, RobotJsonHasMassComAndEveryLinkFrame) {
  const CliResult r = run("robot --robot hrp2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // Independent oracle for the mass: the URDF's own inertials, summed.
  const auto urdf = parse_urdf(std::string(builtin_hrp2_urdf()), "hrp2");
  double mass = 0;
  for (const auto& [name, link] : urdf->links_) mass += link->inertial ? link->inertial->mass : 0.0;
  EXPECT_NEAR(j["total_mass"].get<double>(), mass, 1e-9);
  EXPECT_EQ(j["frames"].size(), urdf->links_.size());
  EXPECT_EQ(j["com"].size(), 3u);
  // World frame: the soles on the floor at z = 0.105 below the ankles, y = -+0.095.
  EXPECT_NEAR(j["frames"]["RLEG_LINK5"][2].get<double>(), 0.105, 1e-12);
  EXPECT_NEAR(j["frames"]["LLEG_LINK5"][1].get<double>(), 0.095, 1e-12);
  EXPECT_NEAR(j["frames"]["RLEG_LINK5"][1].get<double>(), -0.095, 1e-12);
}

TEST_F(Cli, RobotQOverridesThePosture) {
  const std::string q = file("q.json", R"({"CHEST_JOINT1": 0.5})");
  const CliResult r = run("robot --json --q " + q);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  int found = 0;
  for (const auto& joint : j["joints"]) {
    if (joint["name"] != "CHEST_JOINT1") continue;
    EXPECT_EQ(joint["q"].get<double>(), 0.5);
    ++found;
  }
  EXPECT_EQ(found, 1);
}

TEST_F(Cli, ReachWritesTheEpisode) {
  const std::string out = (dir / "episode.json").string();
  const CliResult r = run("reach --target 0.25 -0.15 0.05 --json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  for (const char* key : {"outcome", "cycles", "final_distance", "max_foot_slip", "min_support_margin"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["outcome"], "reached");
  const auto episode = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(episode["cycles"], summary["cycles"]);
  EXPECT_EQ(episode["trace"].size(), summary["cycles"].get<std::size_t>() + 1);
  EXPECT_EQ(episode["joints"].size(), 30u);
  // The skeleton: the root body (the right foot, standing still at its ankle) and 30 more.
  EXPECT_EQ(episode["skeleton"]["parents"].size(), 31u);
  const auto& first = episode["trace"][0]["bodies"];
  const auto& last = episode["trace"].back()["bodies"];
  ASSERT_EQ(first.size(), 31u);
  EXPECT_EQ(first[0], last[0]);
  EXPECT_NEAR(first[0][1].get<double>(), -0.095, 1e-12);
  EXPECT_NEAR(first[0][2].get<double>(), 0.105, 1e-12);
  // The summary's chatter, recounted from the recorded postures: per joint, the steps above 1e-4
  // rad whose sign is opposite to the joint's last such step.
  std::vector<double> last_step(30, 0.0);
  std::vector<int> reversals(30, 0);
  for (std::size_t k = 1; k < episode["trace"].size(); ++k)
    for (std::size_t i = 0; i < 30; ++i) {
      const double dq = episode["trace"][k]["q"][i].get<double>() - episode["trace"][k - 1]["q"][i].get<double>();
      if (std::abs(dq) <= 1e-4) continue;
      reversals[i] += dq * last_step[i] < 0;
      last_step[i] = dq;
    }
  const double seconds = summary["cycles"].get<double>() * episode["period"].get<double>();
  EXPECT_NEAR(summary["chatter"].get<double>(), std::accumulate(reversals.begin(), reversals.end(), 0) / 30.0 / seconds, 1e-9);
  const auto most = std::max_element(reversals.begin(), reversals.end());  // the first of equals
  EXPECT_NEAR(summary["chatter_worst_joint"].get<double>(), *most / seconds, 1e-9);
  EXPECT_EQ(summary.at("chatter_worst_joint_reversals").get<int>(), *most);
  EXPECT_EQ(summary.at("chatter_worst_joint_name"), episode["joints"][most - reversals.begin()]);
  EXPECT_GT(summary["chatter"].get<double>(), 0.0);  // the floor target turns some joints
}

TEST_F(Cli, ReachUsesAGainsFile) {
  // Zero gains: nobody moves, so the episode stalls where it started.
  std::string gains = R"({"gains": {)";
  const auto j = nlohmann::json::parse(run("robot --json").out);
  for (const auto& joint : j["joints"]) gains += "\"" + joint["name"].get<std::string>() + R"(": {"alpha_target": 0, "alpha_com": 0},)";
  gains.back() = '}';
  gains += "}";
  const CliResult r = run("reach --target 0.25 -0.15 0.05 --json --alpha " + file("alpha.json", gains));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["outcome"], "stalled");
}

TEST_F(Cli, HelpOnEveryCommand) {
  for (const char* command : {"", "robot ", "reach "}) {
    const CliResult r = run(std::string(command) + "--help");
    EXPECT_EQ(r.status, 0) << command;
    EXPECT_NE(r.out.find("--"), std::string::npos) << command;
  }
}

TEST_F(Cli, BadTargetsAreRejected) {
  const std::string out = (dir / "never.json").string();
  expect_rejected("reach --target 0.2 nan 0.1 --out " + out, {"--target", "nan"});
  expect_rejected("reach --target 0.2 abc 0.1 --out " + out, {"--target", "abc"});
  expect_rejected("reach --target 0.2 0.1 --out " + out, {"--target"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, UnknownJointsAreRejected) {
  const std::string out = (dir / "never.json").string();
  expect_rejected("reach --target 0.2 -0.1 0.5 --fail RARM_JOINT3,NO_SUCH_JOINT --out " + out, {"--fail", "NO_SUCH_JOINT"});
  expect_rejected("robot --q " + file("q.json", R"({"ELBOW": 1})"), {"q.json", "ELBOW"});
  expect_rejected("robot --q " + file("q.json", R"({"RARM_JOINT3": "bent"})"), {"q.json", "RARM_JOINT3"});
  expect_rejected("robot --posture crouch", {"posture", "crouch"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, BadUrdfsAreRejected) {
  expect_rejected("robot --robot " + (dir / "missing.urdf").string(), {"missing.urdf"});
  expect_rejected("robot --robot " + file("broken.urdf", "<robot name='x'><link name='a'>"), {"broken.urdf"});
  const std::string mimic = file("mimic.urdf", R"(<robot name="m">
    <link name="a"/><link name="b"/><link name="c"/>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1"/></joint></robot>)");
  expect_rejected("robot --robot " + mimic, {"mimic.urdf", "j2", "mimic"});
}

TEST_F(Cli, BadProfilesAreRejected) {
  expect_rejected("robot --profile " + file("p.json", "{ \"hand\": "), {"p.json", "JSON"});
  expect_rejected("robot --profile " + file("p.json", R"({"hands": {"link": "RARM_LINK6"}})"), {"p.json", "hands"});
  expect_rejected("robot --profile " + file("p.json", R"({"hand": {"link": "PAW"}})"), {"p.json", "hand.link", "PAW"});
  expect_rejected("robot --profile " + file("p.json", R"({"soles": [{"link": "RLEG_LINK5", "x": [0.1, -0.1], "y": [0, 1]}]})"),
                  {"p.json", "soles[0].x"});
  expect_rejected("robot --profile " + file("p.json", R"({"postures": {"up": {"RLEG_JOINT3": 3.5}}})"),
                  {"p.json", "postures.up.RLEG_JOINT3", "limits"});
  expect_rejected("robot --profile " + file("p.json", R"({"stall_detours": [[0.2, 0, 0.4], [0.1, "up", 0]]})"),
                  {"p.json", "stall_detours[1]"});
  expect_rejected("robot --profile " + file("p.json", R"({"stall_detours": {"up": [0, 0, 1]}})"), {"p.json", "stall_detours"});
  std::string seventeen_detours = R"({"stall_detours": [[0, 0, 1])";
  for (int k = 1; k < 17; ++k) seventeen_detours += ", [0, 0, 1]";
  expect_rejected("robot --profile " + file("p.json", seventeen_detours + "]}"), {"p.json", "stall_detours", "at most 16"});
  expect_rejected("robot --profile " + file("p.json", R"({"max_acceleration": 0})"), {"p.json", "max_acceleration"});
  expect_rejected("robot --profile " + file("p.json", R"({"max_acceleration": "fast"})"), {"p.json", "max_acceleration"});
  expect_rejected("robot --profile " + file("p.json", R"({"turn_demand": -0.01})"), {"p.json", "turn_demand"});
  expect_rejected("reach --target 0.3 -0.3 0.8 --turn-demand 2", {"--turn-demand"});
  // Collision shapes: a mesh (what a URDF's mesh-only link has), an unknown kind, a negative radius.
  const std::string hand = R"({"hand": {"link": "RARM_LINK6"}, "collision": {"shapes": [{"link": "RARM_LINK6", )";
  expect_rejected("robot --profile " + file("p.json", hand + R"("kind": "mesh", "filename": "hand.stl"}]}})"),
                  {"p.json", "collision.shapes[0].kind", "mesh"});
  expect_rejected("robot --profile " + file("p.json", hand + R"("kind": "cone", "radius": 0.1}]}})"),
                  {"p.json", "collision.shapes[0].kind", "cone"});
  expect_rejected("robot --profile " + file("p.json", hand + R"("kind": "sphere", "centre": [0, 0, 0], "radius": -0.1}]}})"),
                  {"p.json", "collision.shapes[0].radius"});
  expect_rejected("reach --target 0.2 -0.1 0.5 --alpha " + file("a.json", R"({"gains": {"RARM_JOINT3": {"alpha_target": -1}}})"),
                  {"a.json", "RARM_JOINT3", "alpha_target"});
}

TEST_F(Cli, AReferenceUrdfWorksWithoutAProfile) {
  const fs::path ur5 = fs::path(JOINTLY_SHARED_DIR) / "reference-robots/ur5/ur5_robot.urdf";
  if (!fs::exists(ur5)) GTEST_SKIP() << "no " << ur5;
  const CliResult r = run("robot --json --robot " + ur5.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(nlohmann::json::parse(r.out)["total_mass"].get<double>(), 10.0);
}

}  // namespace
}  // namespace jointly
