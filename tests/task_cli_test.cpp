// Tasks as a user gives them: `jointly reach --task FILE`, tasks in scenario files, the deviation
// fitness in an evolution run, and every bad task named in one line with exit status 2 and no
// output file.
#include <jointly/core/error.hpp>
#include <jointly/fitness/scenario.hpp>
#include <jointly/fitness/task_file.hpp>

#include "support/cli_fixture.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

const std::string kCircle = R"({"curve": {"circle": {"centre": [0.3, -0.2, 0.9], "normal": [1, 0, 0], "radius": 0.1}, "spacing": 0.03}})";
const std::string kLine = R"({"waypoints": [[0.3, -0.3, 0.8], [0.3, -0.2, 0.8], [0.3, -0.1, 0.8]], "switch_radius": 0.015})";

class TaskCli : public testing::CliFixture {
 protected:
  nlohmann::json reach_json(const std::string& args) const {
    const CliResult r = run("reach --json " + args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }
  // Refused as a reach task, with no output file, and as a scenario's task.
  void expect_bad_task(const std::string& task, const std::string& key) const {
    const std::string out = (dir / "episode.json").string();
    expect_rejected("reach --task " + file("task.json", task) + " --out " + out, {"task.json", key});
    EXPECT_FALSE(fs::exists(out)) << task;
    expect_rejected("compare default --scenario " + file("s.json", R"({"tasks": [)" + task + "]}"), {"s.json", "tasks[0]." + key});
  }
};

TEST_F(TaskCli, ReachFollowsATaskFileAndSaysHowWell) {
  const nlohmann::json j = reach_json("--task " + file("circle.json", kCircle));
  EXPECT_EQ(j["outcome"], "reached");
  EXPECT_EQ(j["waypoints"], 22);  // ceil(2 pi 0.1 / 0.03) = 21 pieces
  EXPECT_EQ(j["waypoints_passed"], 22);
  // The hand starts 0.47 m from the circle, so it is off the desired path somewhere, but not by
  // more than the circle's diameter.
  EXPECT_GT(j["max_path_deviation"].get<double>(), j["mean_path_deviation"].get<double>());
  EXPECT_GT(j["mean_path_deviation"].get<double>(), 0.0);
  EXPECT_LT(j["max_path_deviation"].get<double>(), 0.2);
  EXPECT_EQ(j["target"], nlohmann::json::array({0.3, -0.2, 1.0}));
}

TEST_F(TaskCli, APointTargetIsOneWaypointAndTheTraceCarriesTheTask) {
  const nlohmann::json j = reach_json("--target 0.3 -0.3 0.8");
  EXPECT_EQ(j["waypoints"], 1);
  EXPECT_EQ(j["waypoints_passed"], 1);
  const std::string out = (dir / "line-episode.json").string();
  ASSERT_EQ(run("reach --task " + file("line.json", kLine) + " --out " + out).status, 0);
  const nlohmann::json e = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(e["task"]["waypoints"].size(), 3u);
  EXPECT_EQ(e["task"]["switch_radius"], 0.015);
  int last = 0;
  for (const auto& cycle : e["trace"]) {
    EXPECT_GE(cycle["waypoint"].get<int>(), last);
    last = cycle["waypoint"];
  }
  EXPECT_EQ(last, 2);
}

// The shapes recorded at the closest approach are where the smallest clearance was: their
// distance to the sphere in the way, worked out here from the shapes' JSON, is that clearance.
TEST_F(TaskCli, AnObstacleEpisodeRecordsTheRobotsShapesAtItsClosestApproach) {
  const std::string task = R"({"waypoints": [[0.35, -0.2, 0.8]],
      "obstacles": [{"kind": "sphere", "centre": [0.213, -0.271, 0.743], "radius": 0.05}]})";
  const std::string out = (dir / "episode.json").string();
  ASSERT_EQ(run("reach --self-collision off --task " + file("task.json", task) + " --out " + out).status, 0);
  const nlohmann::json e = nlohmann::json::parse(slurp(out));
  const nlohmann::json& closest = e["closest_approach"];
  const double clearance = closest["clearance"];
  EXPECT_EQ(clearance, e["min_clearance_obstacles"].get<double>());
  EXPECT_EQ(clearance, e["trace"][closest["cycle"].get<int>()]["clearance_obstacles"].get<double>());
  const Vec3 centre(0.213, -0.271, 0.743);
  auto point = [](const nlohmann::json& p) { return Vec3(p[0], p[1], p[2]); };
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& shape : closest["shapes"]) {
    if (shape["kind"] == "box") continue;  // the soles: far below the sphere
    const Vec3 a = point(shape["kind"] == "sphere" ? shape["centre"] : shape["a"]);
    const Vec3 ab = (shape["kind"] == "sphere" ? a : point(shape["b"])) - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((centre - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    nearest = std::min(nearest, (centre - (a + t * ab)).norm() - shape["radius"].get<double>() - 0.05);
  }
  EXPECT_NEAR(nearest, clearance, 1e-9);
  EXPECT_GT(clearance, 0);
  EXPECT_LT(clearance, 0.06);  // near enough for the avoidance to act
}

// A sphere around the hand where it starts: the episode ends at cycle 0, and reach says why.
TEST_F(TaskCli, ATaskWhoseObstacleOverlapsTheStartPostureSaysSo) {
  const std::string out = (dir / "start.json").string();
  ASSERT_EQ(run("reach --target 0.3 -0.3 0.8 --max-cycles 1 --out " + out).status, 0);
  const nlohmann::json hand = nlohmann::json::parse(slurp(out))["trace"][0]["hand"];
  auto task_with_sphere_at = [&](double dz) {
    const nlohmann::json centre = {hand[0], hand[1], hand[2].get<double>() + dz};
    const nlohmann::json sphere = {{"kind", "sphere"}, {"centre", centre}, {"radius", 0.03}};
    return nlohmann::json{{"waypoints", {{0.3, -0.3, 0.8}}}, {"obstacles", {sphere}}}.dump();
  };
  const std::string overlapping = file("overlap.json", task_with_sphere_at(0));
  const nlohmann::json j = reach_json("--task " + overlapping);
  EXPECT_EQ(j["outcome"], "collided");
  EXPECT_EQ(j["cycles"], 0);
  EXPECT_LT(j["min_clearance_obstacles"].get<double>(), 0);
  const CliResult r = run("reach --task " + overlapping);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("overlaps an obstacle in its start posture"), std::string::npos) << r.out;
  const CliResult clear = run("reach --task " + file("clear.json", task_with_sphere_at(0.5)));  // 50 cm above
  EXPECT_EQ(clear.status, 0) << clear.err;
  EXPECT_EQ(clear.out.find("start posture"), std::string::npos) << clear.out;
}

TEST_F(TaskCli, ATaskFileAndATargetAreOneOrTheOther) {
  expect_rejected("reach --task " + file("line.json", kLine) + " --target 0.3 -0.3 0.8", {"--task", "--target"});
  expect_rejected("reach", {"--target", "--task"});
}

TEST_F(TaskCli, BadTasksAreNamedWithTheirKeyAndValue) {
  expect_bad_task(R"({"waypoints": []})", "waypoints");
  expect_bad_task(R"({"waypoints": [[0.3, -0.3, 0.8]], "switch_radius": 0})", "switch_radius");
  expect_bad_task(R"({"waypoints": [[0.3, -0.3, 0.8]], "switch_radius": -0.01})", "switch_radius");
  expect_bad_task(R"({"waypoints": [[0.3, -0.3, 0.8]], "lead": 1})", "lead");
  expect_bad_task(R"({"waypoints": [[0.3, -0.3, 0.8]], "lead": -0.5})", "lead");
  expect_bad_task(R"({"waypoints": [[0.3, -0.3, 0.8]], "radius": 0.01})", "radius");
  expect_bad_task(R"({"curve": {"polyline": [[0, 0, 0], [0.1, 0, 0]], "spacing": 0}})", "curve.spacing");
  expect_bad_task(R"({"curve": {"polyline": [[0, 0, 0], [0.1, 0, 0]], "spacing": -1}})", "curve.spacing");
  expect_bad_task(R"({"curve": {"polyline": [], "spacing": 0.1}})", "curve.polyline");
  expect_bad_task(R"({"curve": {"polyline": [[0, 0, 0], [1000, 0, 0]], "spacing": 1e-6}})", "curve.spacing");
  expect_bad_task(R"({"curve": {"circle": {"centre": [0, 0, 1], "normal": [0, 0, 0], "radius": 0.1}, "spacing": 0.01}})",
                  "curve.circle.normal");
  expect_bad_task(R"({"curve": {"circle": {"centre": [0, 0, 1], "normal": [0, 0, 1], "radius": 0}, "spacing": 0.01}})",
                  "curve.circle.radius");
  expect_bad_task(R"({"curve": {"circle": {"centre": [0, 0, 1], "normal": [0, 0, 1], "radius": 0.1, "colour": 1}, "spacing": 0.01}})",
                  "curve.circle.colour");
  expect_bad_task(R"({"waypoints": [[0.3, -0.3, 0.8]], "speed": {"shape": "constant", "speed": 0}})", "speed.speed");
  expect_bad_task(R"({"waypoints": [[0.3, -0.3, 0.8]], "speed": {"shape": "constant"}})", "speed.speed");
  expect_bad_task(R"({"waypoints": [[0.3, -0.3, 0.8]], "speed": {"shape": "minimum_jerk", "duration": -2}})", "speed.duration");
  expect_bad_task(R"({"waypoints": [[0.3, -0.3, 0.8]], "speed": {"shape": "constant", "speed": 0.1, "duration": 2}})",
                  "speed.duration");
  expect_bad_task(R"({"waypoints": [[0.3, -0.3, 0.8]], "speed": {"shape": "fast"}})", "speed.shape");
  expect_bad_task(R"({"waypoints": [[0.3, -0.3, 0.8]], "speed": {"shape": "constant", "speed": 0.1, "mode": "both"}})",
                  "speed.mode");
  // Obstacles: a negative radius or size, a normal not of unit length, an unknown kind or key.
  const std::string at = R"({"waypoints": [[0.3, -0.3, 0.8]], "obstacles": [)";
  expect_bad_task(at + R"({"kind": "sphere", "centre": [0.3, 0, 0.5], "radius": -0.1}]})", "obstacles[0].radius");
  expect_bad_task(at + R"({"kind": "capsule", "a": [0, 0, 0], "b": [0, 0, 1], "radius": -1}]})", "obstacles[0].radius");
  expect_bad_task(at + R"({"kind": "box", "centre": [0.3, 0, 0.5], "size": [0.1, -0.2, 0.1]}]})", "obstacles[0].size[1]");
  expect_bad_task(at + R"({"kind": "half_space", "point": [0, 0, 0], "normal": [0, 0, 2]}]})", "obstacles[0].normal");
  expect_bad_task(at + R"({"kind": "half_space", "point": [0, 0, 0], "normal": [0, 0, 0]}]})", "obstacles[0].normal");
  expect_bad_task(at + R"({"kind": "cone", "centre": [0, 0, 0]}]})", "obstacles[0].kind");
  expect_bad_task(at + R"({"kind": "sphere", "centre": [0, 0, 0], "radius": 0.1, "size": 1}]})", "obstacles[0].size");
  // One of waypoints and curve, exactly.
  const std::string both = R"({"waypoints": [[0, 0, 1]], "curve": {"polyline": [[0, 0, 1]], "spacing": 0.1}})";
  expect_rejected("reach --task " + file("task.json", both), {"task.json", "waypoints", "curve"});
  expect_rejected("reach --task " + file("task.json", R"({"switch_radius": 0.01})"), {"task.json", "waypoints", "curve"});
}

TEST_F(TaskCli, SpeedProfilesAreReadIntoTheTask) {
  const Task constant = read_task(nlohmann::json::parse(R"({"waypoints": [[0, 0, 1]], "speed": {"shape": "constant", "speed": 0.1, "mode": "distributed"}})"), "t");
  EXPECT_EQ(constant.speed.shape, SpeedProfile::Shape::constant);
  EXPECT_EQ(constant.speed.mode, SpeedProfile::Mode::distributed);
  EXPECT_EQ(constant.speed.speed, 0.1);
  const Task jerk = read_task(nlohmann::json::parse(R"({"waypoints": [[0, 0, 1]], "speed": {"shape": "minimum_jerk", "duration": 2}})"), "t");
  EXPECT_EQ(jerk.speed.shape, SpeedProfile::Shape::minimum_jerk);
  EXPECT_EQ(jerk.speed.mode, SpeedProfile::Mode::central);
  EXPECT_EQ(jerk.speed.duration, 2.0);
  // The record reads back to the same task.
  const Task again = read_task(task_json(constant), "record");
  EXPECT_EQ(again.waypoints, constant.waypoints);
  EXPECT_EQ(task_json(again), task_json(constant));
}

TEST_F(TaskCli, ACurveSamplesAtMostTheWaypointLimit) {
  auto line = [](double spacing) {
    return nlohmann::json{{"curve", {{"polyline", {{0, 0, 0}, {1, 0, 0}}}, {"spacing", spacing}}}};
  };
  EXPECT_EQ(read_task(line(1.0002e-4), "t").waypoints.size(), kMaxTaskWaypoints);  // 9999 pieces
  EXPECT_THROW(read_task(line(1e-4), "t"), InputError);                            // 10000 pieces
}

TEST_F(TaskCli, ScenariosMixTargetsAndTasksAndReadBack) {
  const std::string scenario = file("s.json", R"({"targets": [[0.3, -0.3, 0.8]], "tasks": [)" + kCircle + "," + kLine +
                                                  R"(], "failure_sets": [["RARM_JOINT3"]]})");
  const Scenario s = load_scenario(scenario);
  ASSERT_EQ(s.targets.size(), 1u);
  ASSERT_EQ(s.tasks.size(), 2u);
  EXPECT_EQ(s.tasks[0].waypoints.size(), 22u);
  EXPECT_EQ(scenario_json(read_scenario(scenario_json(s), "record")), scenario_json(s));
  const CliResult r = run("compare default --scenario " + scenario + " --out " + (dir / "cmp").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json cmp = nlohmann::json::parse(slurp(dir / "cmp.json"));
  EXPECT_EQ(cmp["rows"][0]["episodes"], 6);  // (1 target + 2 tasks) x (no failure + 1 set)
  EXPECT_TRUE(cmp["rows"][0]["fitness"].contains("deviation"));
  // Only tasks is fine too; neither is not.
  EXPECT_EQ(load_scenario(file("t.json", R"({"tasks": [)" + kLine + "]}")).tasks.size(), 1u);
  expect_rejected("compare default --scenario " + file("n.json", R"({"tasks": []})"), {"n.json", "targets and tasks"});
}

TEST_F(TaskCli, TrajectoryEvolutionGivesTheSameBytesOnOneAndTwoThreads) {
  const std::string config = file("c.json", R"({"robot": "hrp2", "scenario": {"tasks": [)" + kCircle + "," + kLine +
                                                R"(], "max_cycles": 1000}, "fitness": "deviation", "optimizer": {"name": "ga"},
      "population": 6, "generations": 2, "seed": 4})");
  std::string alpha[2];
  for (int threads : {1, 2}) {
    const std::string out = (dir / ("t" + std::to_string(threads))).string();
    const CliResult r = run("evolve --config " + config + " --out " + out + " --threads " + std::to_string(threads));
    ASSERT_EQ(r.status, 0) << r.err;
    alpha[threads - 1] = slurp(fs::path(out) / "alpha.json");
  }
  EXPECT_EQ(alpha[0], alpha[1]);
  const nlohmann::json j = nlohmann::json::parse(alpha[0]);
  EXPECT_EQ(j["fitness"]["name"], "deviation");
  EXPECT_LT(j["fitness"]["value"].get<double>(), 0.1);  // every episode reached: a deviation in metres
}

}  // namespace
}  // namespace jointly
