// The newer surfaces (view, compare, study, tolerance, sample-targets, tasks) as a careless script
// would use them: an output that is an input or a directory, a reader pointed at a FIFO, damaged
// files of a finished study, slips in comma lists and JSON. Each ends in one line with exit
// status 2 before any work, or in a correct run; none destroys a file or counts wrong silently.
#include "support/cli_fixture.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

class SurfacesHardening : public testing::CliFixture {
 protected:
  // A short recorded episode: the page's input.
  std::string episode(const std::string& name) const {
    const CliResult r = run("reach --target 0.3 -0.2 0.7 --max-cycles 20 --out " + (dir / name).string());
    EXPECT_EQ(r.status, 0) << r.err;
    return (dir / name).string();
  }
  // `args` under a time limit: a reader that blocks shows as a status other than 2.
  int status_within(const std::string& args, int seconds) const {
    const std::string command = "timeout " + std::to_string(seconds) + " " + JOINTLY_CLI + " " + args + " >" +
                                (dir / "stdout").string() + " 2>" + (dir / "stderr").string() + " </dev/null";
    const int raw = std::system(command.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  static std::size_t fields(const std::string& line) { return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1; }
};

TEST_F(SurfacesHardening, ViewRefusesToWriteItsPageOverTheEpisodeUnderAnyName) {
  const std::string e = episode("e.json");
  const std::string before = slurp(e);
  fs::create_directories(dir / "sub");
  fs::create_symlink(e, dir / "link.json");
  for (const std::string& out : {(dir / "." / "e.json").string(), (dir / "sub" / ".." / "e.json").string(),
                                 fs::absolute(e).string(), (dir / "link.json").string()})
    expect_rejected("view " + e + " --out " + out, {out, "is the input", "e.json"});
  EXPECT_EQ(slurp(e), before);  // the episode is whole
  const CliResult page = run("view " + e + " --out " + (dir / "e.html").string());
  EXPECT_EQ(page.status, 0) << page.err;
}

TEST_F(SurfacesHardening, CompareRefusesOutputsThatAreItsInputs) {
  const std::string scenario = file("s.json", R"({"targets": [[0.3, -0.2, 0.7]], "max_cycles": 50})");
  const std::string before = slurp(scenario);
  // --out s writes s.json and s.csv: s.json is the scenario.
  expect_rejected("compare default --scenario " + scenario + " --out " + (dir / "s").string(), {"s.json", "is the input"});
  EXPECT_EQ(slurp(scenario), before);
}

TEST_F(SurfacesHardening, AFifoIsRefusedBeforeItIsOpened) {
  const fs::path fifo = dir / "task.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(status_within("reach --task " + fifo.string(), 60), 2);
  EXPECT_NE(slurp(dir / "stderr").find("not a regular file (a FIFO)"), std::string::npos) << slurp(dir / "stderr");
  EXPECT_EQ(status_within("compare default --scenario " + fifo.string(), 60), 2);
}

TEST_F(SurfacesHardening, OutputsThatAreDirectoriesAreRefusedBeforeTheWork) {
  const std::string config = file("c.json", R"({"scenario": {"targets": [[0.3, -0.2, 0.7]], "max_cycles": 50},
    "fitness": "energy", "population": 3, "generations": 1})");
  fs::create_directories(dir / "run" / "alpha.json");
  expect_rejected("evolve --config " + config + " --out " + (dir / "run").string(), {"alpha.json", "is a directory"});
  EXPECT_FALSE(fs::exists(dir / "run" / "checkpoint.json"));

  const std::string study = file("study.json", R"({"base": "c.json", "fitness": ["energy"], "seeds": [1]})");
  fs::create_directories(dir / "st" / "runs.csv");
  expect_rejected("study --config " + study + " --out " + (dir / "st").string(), {"runs.csv", "is a directory"});
  EXPECT_FALSE(fs::exists(dir / "st" / "energy-ga"));  // no run was made

  fs::create_directories(dir / "tol" / "curve.csv");
  expect_rejected("tolerance --k 0 --trials 1 --targets 1 --out " + (dir / "tol").string(), {"curve.csv", "is a directory"});
  expect_rejected("tolerance --k 0 --trials 1 --targets 1 --out " + file("plain", "") + "/d",
                  {"plain", "is not a directory"});
}

TEST_F(SurfacesHardening, ALongLegalFileNameIsWritten) {
  const std::string name = std::string(245, 'e') + ".json";  // 250 bytes: a temporary beside it would pass 255
  const CliResult r = run("reach --target 0.3 -0.2 0.7 --max-cycles 5 --out " + (dir / name).string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(slurp(dir / name)).contains("trace"));
  // compare writes FILE.json (255 bytes, the longest legal name) and FILE.csv, whose temporaries
  // share one shortened prefix.
  const std::string base = (dir / std::string(250, 'c')).string();
  const std::string scenario = file("s.json", R"({"targets": [[0.3, -0.2, 0.7]], "max_cycles": 5})");
  const CliResult c = run("compare default --scenario " + scenario + " --out " + base);
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(base + ".json"))["rows"].size(), 1u);
  EXPECT_EQ(lines(slurp(base + ".csv")).size(), 2u);  // a header and the default gains' row
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST_F(SurfacesHardening, AGainsFileWhoseNameEndsInHashAndDigitsIsThatFile) {
  // The message names a key inside the file g#1: that file was read, not member 1 of a front g.
  file("g#1", R"({"gains": {"NO_SUCH_JOINT": {"alpha_target": 0.1}}})");
  expect_rejected("reach --target 0.3 -0.2 0.7 --alpha " + (dir / "g#1").string(), {"g#1: gains.NO_SUCH_JOINT"});
  file("g#2", R"({"gains": {"RARM_JOINT3": {"alpha_target": 0.1}}})");
  const CliResult r = run("reach --target 0.3 -0.2 0.7 --max-cycles 5 --json --alpha " + (dir / "g#2").string());
  EXPECT_EQ(r.status, 0) << r.err;
  // With no such file, "h#1" is member 1 of the front h, and h is missing.
  expect_rejected("reach --target 0.3 -0.2 0.7 --alpha " + (dir / "h#1").string(), {"/h:", "cannot open"});
}

TEST_F(SurfacesHardening, CommaListsRefuseEmptyAndRepeatedItems) {
  expect_rejected("tolerance --k 1,1", {"--k", "'1,1'", "twice"});
  expect_rejected("tolerance --k 0,,2", {"--k", "'0,,2'", "empty item"});
  expect_rejected("tolerance --k 0,", {"--k", "empty item"});
  expect_rejected("tolerance --k , --trials 1", {"--k", "','", "empty item"});
  expect_rejected("tolerance --pool , --trials 1", {"--pool", "','"});
  expect_rejected("tolerance --pool RARM_JOINT0,RARM_JOINT1 --k 0,3", {"--k", "'3'", "from 0 to 2"});
  expect_rejected("reach --target 0.3 -0.2 0.7 --fail , --json", {"--fail", "','"});
  expect_rejected("reach --target 0.3 -0.2 0.7 --fail RARM_JOINT0,", {"--fail", "empty item"});
  expect_rejected("certify --target 0.3 -0.2 0.7 --fail RARM_JOINT0,RARM_JOINT0", {"--fail", "twice"});
}

TEST_F(SurfacesHardening, EmptyOptionValuesAreRefused) {
  expect_rejected("reach --target 0.3 -0.2 0.7 --out ''", {"--out", "must not be empty"});
  expect_rejected("reach --target 0.3 -0.2 0.7 --support-leg ''", {"--support-leg", "must not be empty"});
  expect_rejected("tolerance --k ''", {"--k", "must not be empty"});
  expect_rejected("sample-targets --n 2 --spacing 0.01", {"--spacing", "--paths"});
}

TEST_F(SurfacesHardening, ACurveWithNoCertifiedTrialWritesNoNan) {
  // Every free joint locked: the hand cannot move, the oracle certifies nothing.
  const CliResult r = run("tolerance --pool RARM_JOINT0,RARM_JOINT1 --k 2 --trials 2 --targets 1 --out " + (dir / "t").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> curve = lines(slurp(dir / "t" / "curve.csv"));
  ASSERT_EQ(curve.size(), 2u);
  EXPECT_EQ(fields(curve[1]), fields(curve[0]));
  const std::string all = slurp(dir / "t" / "curve.csv") + slurp(dir / "t" / "trials.csv") + r.out;
  EXPECT_EQ(all.find("nan"), std::string::npos) << all;
}

TEST_F(SurfacesHardening, CertifyLeavesOutTheSupportMarginOfAFixedBase) {
  const std::string urdf = file("arm.urdf", R"(<robot name="arm">
  <link name="base"><inertial><mass value="2"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="upper"><inertial><origin xyz="0.25 0 0"/><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="2"/></joint>
  <joint name="wrist" type="fixed"><parent link="upper"/><child link="tip"/><origin xyz="0.5 0 0"/></joint>
</robot>)");
  const CliResult r = run("certify --robot " + urdf + " --target 0 0.5 0 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "reachable");
  EXPECT_FALSE(j.contains("support_margin"));
  EXPECT_EQ(r.out.find("null"), std::string::npos) << r.out;
  // HRP-2 stands on its soles: the margin is there.
  const CliResult h = run("certify --target 0.3 -0.2 0.7 --json");
  ASSERT_EQ(h.status, 0) << h.err;
  EXPECT_TRUE(nlohmann::json::parse(h.out).contains("support_margin"));
}

TEST_F(SurfacesHardening, JsonSlipsAreSaidInOurWords) {
  const std::string task = file("dup.json", R"({"waypoints": [[0.3, -0.2, 0.7]], "switch_radius": -1, "switch_radius": 0.02})");
  expect_rejected("reach --task " + task, {"dup.json: switch_radius", "twice"});
  const std::string nested = file("nested.json", R"({"tasks": [{"waypoints": [[0.3, -0.2, 0.7]]}, {"lead": 0.1, "lead": 0.2}]})");
  expect_rejected("compare default --scenario " + nested, {"nested.json: tasks[1].lead", "twice"});
  const std::string broken = file("broken.json", "{\"waypoints\": [[0.3, -0.2, 0.7]],\n  \"switch_radius\": }");
  const CliResult r = run("reach --task " + broken);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("broken.json: line 2, column 20: not valid JSON: unexpected '}'"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << r.err;
}

TEST_F(SurfacesHardening, SampledPathsTheReadersWouldRefuseAreNotWritten) {
  const std::string out = (dir / "s.json").string();
  const CliResult r = run("sample-targets --n 800 --paths 20 --spacing 0.005 --out " + out);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("more than 1000000 waypoints"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// A finished study whose run files were damaged: the run is made again (its evaluations counted
// from its own history, never from the damage), and a wall time that is not a number is left empty.
TEST_F(SurfacesHardening, AStudyMakesADamagedRunAgainAndNeverCountsTheDamage) {
  file("c.json", R"({"scenario": {"targets": [[0.3, -0.2, 0.7]], "max_cycles": 100},
    "fitness": "energy", "population": 3, "generations": 1, "checkpoint_every": 1})");
  const std::string study = file("study.json", R"({"base": "c.json", "fitness": ["energy"], "seeds": [1]})");
  const std::string out = (dir / "st").string();
  ASSERT_EQ(run("study --config " + study + " --out " + out).status, 0);
  const fs::path run_dir = dir / "st" / "energy-ga" / "seed-1";
  const std::string history = slurp(run_dir / "history.csv");
  const std::vector<std::string> runs = lines(slurp(dir / "st" / "runs.csv"));
  ASSERT_EQ(runs.size(), 2u);
  for (const std::string& damage : {std::string("generation,evaluations,best_fitness\n"), std::string("7\n"),
                                    lines(history)[0] + "\n5,abc\n", std::string()}) {
    std::ofstream(run_dir / "history.csv", std::ios::trunc) << damage;
    const CliResult r = run("study --config " + study + " --out " + out + " --resume");
    ASSERT_EQ(r.status, 0) << damage << r.err;
    EXPECT_NE(r.err.find("making the run again"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(run_dir / "history.csv"), history);
    const std::vector<std::string> again = lines(slurp(dir / "st" / "runs.csv"));
    ASSERT_EQ(again.size(), 2u);
    EXPECT_EQ(again[1].substr(0, again[1].rfind(',')), runs[1].substr(0, runs[1].rfind(',')));  // all but the wall time
  }
  std::ofstream(run_dir / "wall_time_s.txt", std::ios::trunc) << "x,y\n";
  const CliResult r = run("study --config " + study + " --out " + out + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("not a number of seconds"), std::string::npos) << r.err;
  const std::vector<std::string> table = lines(slurp(dir / "st" / "runs.csv"));
  ASSERT_EQ(table.size(), 2u);
  EXPECT_EQ(fields(table[1]), fields(table[0]));
  EXPECT_EQ(table[1].back(), ',');  // the wall time, unknown
}

}  // namespace
}  // namespace jointly
