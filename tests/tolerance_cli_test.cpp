// `jointly certify` and `jointly tolerance` run as a user would: the certified posture re-checked
// with the forward kinematics, a tiny failure experiment end to end (the same bytes on 1 and 2
// threads, the curve's counts and Wilson intervals recomputed from the trials), and bad input.
#include <jointly/robots/robot.hpp>

#include "support/cli_fixture.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

class ToleranceCli : public testing::CliFixture {};

TEST_F(ToleranceCli, CertifiedPostureHoldsTheFootAndReachesTheTarget) {
  const CliResult r = run("certify --target 0.25 -0.15 0.05 --fail RARM_JOINT3 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["verdict"], "reachable");
  const Robot robot = load_robot("hrp2");
  const Eigen::VectorXd q0 = posture(robot, robot.start_posture);
  const Eigen::VectorXd q = with_joint_values(robot, q0, j["posture"], "answer");
  const int elbow = robot.model.joint_index("RARM_JOINT3");
  EXPECT_EQ(q[elbow], q0[elbow]);
  Data data = make_data(robot.model);
  set_configuration(robot.model, data, q);
  forward_kinematics(robot.model, data);
  EXPECT_LT((world_point(robot.model, data, robot.hand) - Vec3(0.25, -0.15, 0.05)).norm(), 0.01);
  const Frame start = [&] {
    Data d = make_data(robot.model);
    set_configuration(robot.model, d, q0);
    forward_kinematics(robot.model, d);
    return sole_frame(robot, d, robot.soles[1]);
  }();
  const Frame now = sole_frame(robot, data, robot.soles[1]);
  EXPECT_LT((now.translation - start.translation).norm(), 1e-6);
  EXPECT_LT((now.rotation - start.rotation).norm(), 1e-6);
  const SupportPolygon polygon = stance_controller(robot, q0, robot.default_gains).support;
  EXPECT_GE(support_geometry(polygon, center_of_mass(robot.model, data).head<2>()).edge_distance, 0.01);
}

TEST_F(ToleranceCli, FarTargetIsUnknown) {
  const CliResult r = run("certify --target 0.3 -5.2 0.7");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("unknown", 0), 0u) << r.out;
}

std::vector<std::vector<std::string>> rows_of(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    std::istringstream cell_stream(line);
    for (std::string cell; std::getline(cell_stream, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

TEST_F(ToleranceCli, TinyRunIsTheSameOnOneAndTwoThreadsAndItsCurveAddsUp) {
  const std::string args = "tolerance --targets 3 --k 0,2,12 --trials 3 --seed 7 ";
  const CliResult one = run(args + "--threads 1 --out " + (dir / "one").string());
  ASSERT_EQ(one.status, 0) << one.err;
  const CliResult two = run(args + "--threads 2 --out " + (dir / "two").string());
  ASSERT_EQ(two.status, 0) << two.err;
  const std::string trials = slurp(dir / "one" / "trials.csv");
  EXPECT_EQ(trials, slurp(dir / "two" / "trials.csv"));
  EXPECT_EQ(slurp(dir / "one" / "curve.csv"), slurp(dir / "two" / "curve.csv"));
  EXPECT_NE(one.err.find("ETA"), std::string::npos);

  const auto t = rows_of(trials);
  ASSERT_EQ(t.size(), 1u + 3 * 3);
  ASSERT_EQ(t[0][0], "k");
  std::map<int, std::array<int, 4>> counts;  // trials, reached, oracle-reachable, reached among those
  for (std::size_t r = 1; r < t.size(); ++r) {
    ASSERT_EQ(t[r].size(), t[0].size()) << r;
    const int k = std::stoi(t[r][0]);
    const std::string& failed = t[r][2];
    EXPECT_EQ(failed.empty() ? 0 : std::count(failed.begin(), failed.end(), ';') + 1, k) << failed;
    const bool reached = t[r][9] == "reached", reachable = t[r][6] == "reachable";
    if (reached) {
      EXPECT_LT(std::stod(t[r][11]), 0.01);
    }
    auto& c = counts[k];
    ++c[0];
    c[1] += reached;
    c[2] += reachable;
    c[3] += reached && reachable;
  }
  EXPECT_EQ(counts[0][2], 3);  // with no failure every target is certified: that is how they are drawn
  const auto curve = rows_of(slurp(dir / "one" / "curve.csv"));
  ASSERT_EQ(curve.size(), 4u);
  for (std::size_t r = 1; r < curve.size(); ++r) {
    const auto& c = counts[std::stoi(curve[r][0])];
    EXPECT_EQ(std::stoi(curve[r][1]), c[0]);
    EXPECT_EQ(std::stoi(curve[r][2]), c[1]);
    EXPECT_EQ(std::stoi(curve[r][3]), c[2]);
    EXPECT_EQ(std::stoi(curve[r][4]), c[3]);
    if (c[2] == 0) continue;
    // The Wilson score interval, z = 1.96.
    const double n = c[2], p = c[3] / n, z = 1.959963984540054;
    const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
    const double half = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
    EXPECT_NEAR(std::stod(curve[r][6]), std::max(0.0, centre - half), 1e-8);
    EXPECT_NEAR(std::stod(curve[r][7]), std::min(1.0, centre + half), 1e-8);
  }
}

// trials.csv holds each target to the last bit: `reach` on it, with the trial's failures and the
// self-collision objective off as in `tolerance`, runs the trial's own episode. (Printed to ten
// digits, the 2059-cycle trial of this run ended otherwise.)
TEST_F(ToleranceCli, EveryTrialReplaysThroughReach) {
  const CliResult r = run("tolerance --targets 4 --k 5 --trials 4 --seed 9 --out " + (dir / "run").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto t = rows_of(slurp(dir / "run" / "trials.csv"));
  ASSERT_EQ(t.size(), 1u + 4);
  for (std::size_t row = 1; row < t.size(); ++row) {
    std::string failed = t[row][2];
    std::replace(failed.begin(), failed.end(), ';', ',');
    const CliResult replay = run("reach --target " + t[row][3] + " " + t[row][4] + " " + t[row][5] +
                                 " --self-collision off --json" + (failed.empty() ? "" : " --fail " + failed));
    ASSERT_EQ(replay.status, 0) << replay.err;
    const auto j = nlohmann::json::parse(replay.out);
    EXPECT_EQ(j["outcome"], t[row][9]) << "trial " << row;
    EXPECT_EQ(j["cycles"].get<int>(), std::stoi(t[row][10])) << "trial " << row;
    const double distance = std::stod(t[row][11]);
    EXPECT_NEAR(j["final_distance"].get<double>(), distance, 1e-9 * std::max(1.0, distance)) << "trial " << row;
  }
}

TEST_F(ToleranceCli, BadInputLeavesNoOutputDirectory) {
  const std::string out = " --out " + (dir / "result").string();
  expect_rejected("tolerance --targets 2 --trials 2 --k 0,25" + out, {"--k", "25"});  // the pool has 24 joints
  expect_rejected("tolerance --targets 2 --trials 2 --k 0,3 --pool CHEST_JOINT0,RARM_JOINT1" + out, {"--k", "3"});
  expect_rejected("tolerance --targets 2 --trials 0" + out, {"--trials"});
  expect_rejected("tolerance --targets 2 --trials 2 --pool CHEST_JOINT0,NO_SUCH_JOINT" + out, {"--pool", "NO_SUCH_JOINT"});
  expect_rejected("certify --target 0.3 -0.2 nan", {"--target"});
  expect_rejected("certify --target 0.3 -0.2 0.7 --fail NO_SUCH_JOINT", {"--fail", "NO_SUCH_JOINT"});
  EXPECT_FALSE(fs::exists(dir / "result"));
}

}  // namespace
}  // namespace jointly
