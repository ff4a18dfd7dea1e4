// Issue 11's defect classes, one regression test each: what once crashed, hung or was accepted
// absurdly now ends in one line naming the file and key with exit status 2, or in a correct run.
#include <jointly/core/support.hpp>

#include "support/cli_fixture.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <sys/stat.h>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

// A planar two-link arm on a fixed base, each link 0.5 m along x, turning about z: the hand (the
// tip) reaches every point of the annulus 0 < r <= 1 in the plane z = 0.
std::string arm_urdf(const std::string& extra = "", const std::string& second_joint_type = "revolute") {
  return R"(<robot name="arm">
  <link name="base"><inertial><mass value="2"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="upper"><inertial><origin xyz="0.25 0 0"/><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.25 0 0"/><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="2"/></joint>
  <joint name="elbow" type=")" + second_joint_type + R"("><parent link="upper"/><child link="fore"/><origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="2"/></joint>
  <joint name="wrist" type="fixed"><parent link="fore"/><child link="tip"/><origin xyz="0.5 0 0"/></joint>)" +
         extra + "\n</robot>\n";
}

// A serial chain of n revolute joints.
std::string chain_urdf(int n) {
  std::string s = "<robot name=\"chain\">\n<link name=\"l0\"><inertial><mass value=\"1\"/>"
                  "<inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n";
  for (int i = 1; i <= n; ++i)
    s += "<link name=\"l" + std::to_string(i) + "\"/><joint name=\"j" + std::to_string(i) +
         "\" type=\"revolute\"><parent link=\"l" + std::to_string(i - 1) + "\"/><child link=\"l" + std::to_string(i) +
         "\"/><origin xyz=\"0 0 0.001\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n";
  return s + "</robot>\n";
}

class Hardening : public testing::CliFixture {
 protected:
  nlohmann::json json_of_run(const std::string& args) const {
    const CliResult r = run(args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }
  // A tiny GA run on HRP-2 (60 genes), paused after one generation: its checkpoint.
  std::string paused_run(const std::string& out) const {
    const std::string config = file("tiny.json", R"({"scenario": {"targets": [[0.25, -0.15, 0.05]], "max_cycles": 100},
      "fitness": "energy", "population": 3, "generations": 2, "seed": 5, "checkpoint_every": 1})");
    const CliResult r = run("evolve --config " + config + " --out " + (dir / out).string() + " --pause-after 1");
    EXPECT_EQ(r.status, 0) << r.err;
    return config;
  }
};

// Class 1: a fixed-base arm (no soles) reaches, with no balance objective.
TEST(SupportPolygon, FewerThanThreePointsOrALineBoundNothing) {
  EXPECT_TRUE(convex_support({}).empty());
  EXPECT_TRUE(convex_support({{1, 2}}).empty());
  EXPECT_TRUE(convex_support({{0, 0}, {1, 1}, {2, 2}, {3, 3}}).empty());
  EXPECT_FALSE(convex_support({{0, 0}, {1, 0}, {0, 1}}).empty());
}

TEST_F(Hardening, Class1AFixedBaseArmReachesWithoutBalance) {
  const std::string urdf = file("arm.urdf", arm_urdf());
  // (0.5, 0.5, 0): shoulder at +90 degrees, elbow at -90 degrees.
  const auto e = json_of_run("reach --robot " + urdf + " --target 0.5 0.5 0 --json");
  EXPECT_EQ(e["outcome"], "reached");
  EXPECT_LT(e["final_distance"].get<double>(), 0.01);
  EXPECT_EQ(e["min_support_margin"].get<double>(), 0.0);
  // A profile with no soles is the same fixed base, on the built-in HRP-2 too.
  const auto h = json_of_run("reach --target 0.3 -0.3 0.2 --json --robot hrp2 --profile " +
                             file("p.json", R"({"hand": {"link": "RARM_LINK6"}, "soles": []})"));
  EXPECT_EQ(h["min_support_margin"].get<double>(), 0.0);
  const std::string scenario = file("s.json", R"({"targets": [[0.5, 0.5, 0], [0.2, 0.6, 0]], "max_cycles": 3000})");
  const CliResult c = run("compare default --robot " + urdf + " --scenario " + scenario);
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("2/2"), std::string::npos) << c.out;
}

// Found by the mutation test: a robot without moving joints runs, but has no gains to evolve
// (NLopt threw on a problem of dimension 0).
TEST_F(Hardening, ARobotWithoutMovingJointsHasNothingToEvolve) {
  const std::string urdf = file("one.urdf", R"(<robot name="one"><link name="a"><inertial><mass value="1"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>)");
  EXPECT_EQ(json_of_run("reach --json --robot " + urdf + " --target 0 0 1")["final_distance"].get<double>(), 1.0);
  for (const char* optimizer : {R"({"name": "ga"})", R"({"name": "nlopt", "algorithm": "esch"})"})
    expect_rejected("evolve --out " + (dir / "o").string() + " --config " +
                        file("c.json", R"({"robot": "one.urdf", "scenario": {"targets": [[0, 0, 1]]}, "fitness": "energy",
                          "optimizer": )" + std::string(optimizer) + "}"),
                    {"one", "no moving joints"});
}

// Class 2: a directory, a symlink loop, a dangling symlink or an unreadable file, for every input.
TEST_F(Hardening, Class2NotAFileIsNamed) {
  fs::create_directory(dir / "folder");
  fs::create_symlink(dir / "loop_a", dir / "loop_b");
  fs::create_symlink(dir / "loop_b", dir / "loop_a");
  fs::create_symlink(dir / "nowhere", dir / "dangling");
  const std::string config = file("c.json", R"({"scenario": {"targets": [[0.3, -0.3, 0.8]]}, "fitness": "energy"})");
  for (const char* name : {"folder", "loop_a", "dangling"}) {
    const std::string p = (dir / name).string();
    expect_rejected("robot --robot " + p, {p});
    expect_rejected("robot --profile " + p, {p});
    expect_rejected("robot --q " + p, {p});
    expect_rejected("reach --target 0.2 -0.1 0.5 --alpha " + p, {p});
    expect_rejected("compare default --scenario " + p, {p});
    expect_rejected("evolve --config " + p, {p});
  }
  // The checkpoint path: a directory where checkpoint.json should be.
  fs::create_directories(dir / "out" / "checkpoint.json");
  expect_rejected("evolve --resume --config " + config + " --out " + (dir / "out").string(), {"checkpoint.json"});
  const std::string locked = file("locked.json", "{}");
  ::chmod(locked.c_str(), 0);
  if (::geteuid() != 0) expect_rejected("robot --profile " + locked, {locked, "Permission denied"});
}

// Class 3: a number beyond double range, in each kind of JSON file.
TEST_F(Hardening, Class3NumbersBeyondDoubleRangeAreNamed) {
  expect_rejected("robot --profile " + file("p.json", R"({"default_gains": {"alpha_target": 1e400}})"), {"p.json", "1e400"});
  expect_rejected("robot --q " + file("q.json", R"({"RARM_JOINT0": -1e999})"), {"q.json"});
  expect_rejected("reach --target 0.2 -0.1 0.5 --alpha " + file("a.json", R"({"gains": {"RARM_JOINT0": {"alpha_com": 1e400}}})"),
                  {"a.json"});
  expect_rejected("compare default --scenario " + file("s.json", R"({"targets": [[1e400, 0, 0]]})"), {"s.json"});
  expect_rejected("evolve --config " + file("c.json", R"({"scenario": {"targets": [[0, 0, 0]]}, "fitness": "energy", "seed": 1e400})"),
                  {"c.json"});
}

// Class 4: limits on size and nesting, and a tree builder without recursion.
TEST_F(Hardening, Class4DeepAndHugeInputsHitALimit) {
  expect_rejected("robot --profile " + file("deep.json", std::string(100000, '[') + std::string(100000, ']')),
                  {"deep.json", "nested deeper than 64"});
  std::string deep = "<robot name='x'>";
  for (int i = 0; i < 200000; ++i) deep += "<a>";
  expect_rejected("robot --robot " + file("deep.urdf", deep), {"deep.urdf", "nested deeper than 100"});
  expect_rejected("robot --robot /dev/zero", {"/dev/zero", "not a regular file (a character device)"});
  expect_rejected("robot --robot " + file("huge.urdf", std::string((16 << 20) + 1, ' ')), {"huge.urdf", "larger than the limit of 16 MiB"});
  expect_rejected("robot --robot " + file("long.urdf", chain_urdf(10000)), {"long.urdf", "more than 1000 joints"});
  const auto longest = json_of_run("robot --json --robot " + file("ok.urdf", chain_urdf(1000)));
  ASSERT_EQ(longest["joints"].size(), 1000u);
  // The hand is the end of the chain: 1000 links of 1 mm above the base.
  EXPECT_NEAR(longest["hand"][2].get<double>(), 1.0, 1e-9);
}

// Class 5: a link graph that is not one tree.
TEST_F(Hardening, Class5ADetachedLoopIsRefusedNamingItsLinks) {
  const std::string loop = R"(<link name="ring_a"/><link name="ring_b"/>
  <joint name="ab" type="fixed"><parent link="ring_a"/><child link="ring_b"/></joint>
  <joint name="ba" type="fixed"><parent link="ring_b"/><child link="ring_a"/></joint>)";
  const std::string urdf = file("loop.urdf", arm_urdf(loop));
  expect_rejected("robot --robot " + urdf, {"loop.urdf", "ring_a", "ring_b", "one tree"});
  const std::string profile = file("p.json", R"({"soles": [{"link": "ring_a", "x": [-0.1, 0.1], "y": [-0.1, 0.1]}]})");
  expect_rejected("reach --target 0.5 0.5 0 --robot " + urdf + " --profile " + profile, {"loop.urdf", "ring_a"});
}

// Class 6: masses, inertias, limits and axes that would make NaN.
TEST_F(Hardening, Class6AbsurdPhysicsIsRefused) {
  auto with = [](std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  const std::string arm = arm_urdf();
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {with(arm, R"(<mass value="1"/>)", R"(<mass value="-1"/>)"), {"upper", "mass"}},
      {with(arm, R"(<mass value="1"/>)", R"(<mass value="nan"/>)"), {"line 3", "mass", "nan"}},
      {with(arm, R"(ixx="0.1")", R"(ixx="-5")"), {"upper", "inertia"}},
      {with(arm, R"(lower="-3" upper="3")", R"(lower="3" upper="-3")"), {"shoulder", "lower limit above upper"}},
      {with(arm, R"(lower="-3" upper="3")", R"(lower="-3" upper="1e300")"), {"shoulder", "upper limit", "1e+300"}},
      {with(arm, R"(<axis xyz="0 0 1"/>)", R"(<axis xyz="0 0 0"/>)"), {"shoulder", "axis"}},
      {with(arm, R"(velocity="2")", R"(velocity="-2")"), {"shoulder", "velocity"}},
      {with(with(with(arm, R"(<mass value="2"/>)", R"(<mass value="0"/>)"), R"(<mass value="1"/>)", R"(<mass value="0"/>)"),
            R"(<mass value="1"/>)", R"(<mass value="0"/>)"),
       {"total mass is 0 kg"}},
  };
  for (const auto& [urdf, mentions] : cases) {
    std::vector<std::string> words = mentions;
    words.push_back("bad.urdf");
    expect_rejected("robot --robot " + file("bad.urdf", urdf), words);
  }
}

// Class 7: integers are read at full width, never narrowed.
TEST_F(Hardening, Class7IntegersAreNotNarrowed) {
  const std::string base = R"("scenario": {"targets": [[0.3, -0.3, 0.8]]}, "fitness": "energy")";
  for (const char* value : {"4294967295", "4294967297", "-4294967295", "18446744073709551615"})
    expect_rejected("evolve --config " + file("c.json", "{" + base + R"(, "population": )" + value + "}"),
                    {"c.json", "population", "from 2 to 10000", value});
  expect_rejected("evolve --config " + file("c.json", "{" + base + R"(, "generations": 4294967296})"),
                  {"c.json", "generations", "4294967296"});
  expect_rejected("compare default --scenario " + file("s.json", R"({"targets": [[0, 0, 0]], "max_cycles": 4294967297})"),
                  {"s.json", "max_cycles"});
}

// Class 8: every number finite and in range; no null, nan or inf in any output.
TEST_F(Hardening, Class8NumbersOutOfRangeAreRefusedAndOutputsStayFinite) {
  const std::string out = (dir / "never.json").string();
  expect_rejected("reach --target 0.2 -0.1 0.5 --tolerance nan --out " + out, {"--tolerance", "nan"});
  expect_rejected("reach --target 1e308 0 0 --out " + out, {"--target", "1e308", "from -1000 to 1000"});
  EXPECT_FALSE(fs::exists(out));
  // A continuous joint has no limits: robot --json leaves them out rather than writing null.
  const CliResult r = run("robot --json --robot " + file("arm.urdf", arm_urdf("", "continuous")));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* word : {"null", "nan", "inf"}) EXPECT_EQ(r.out.find(word), std::string::npos) << word;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["joints"][1].contains("lower"));
  EXPECT_EQ(j["joints"][0]["lower"].get<double>(), -3.0);
}

// Class 9: a checkpoint is validated in full against the run config before resuming.
TEST_F(Hardening, Class9ABrokenCheckpointIsRefusedNamingTheKey) {
  const std::string config = paused_run("r");
  const fs::path checkpoint = dir / "r" / "checkpoint.json";
  const auto good = nlohmann::json::parse(slurp(checkpoint));
  ASSERT_EQ(good["state"]["population"][0]["genes"].size(), 60u);
  auto resume_with = [&](const std::function<void(nlohmann::json&)>& change, const std::vector<std::string>& mentions) {
    nlohmann::json j = good;
    change(j);
    std::ofstream(checkpoint) << j.dump();
    std::vector<std::string> words = mentions;
    words.push_back("checkpoint.json");
    expect_rejected("evolve --resume --config " + config + " --out " + (dir / "r").string(), words);
    EXPECT_FALSE(fs::exists(dir / "r" / "alpha.json"));
  };
  resume_with([](auto& j) { j["state"]["population"] = nlohmann::json::array(); }, {"state.population", "expected 3"});
  resume_with([](auto& j) { j["state"]["population"].erase(1); j["state"]["population"].erase(1); }, {"state.population"});
  resume_with([](auto& j) { j["state"]["history"] = nlohmann::json::array(); }, {"state.history"});
  resume_with([](auto& j) { j["state"]["population"][1]["genes"] = nlohmann::json::array(); }, {"population[1].genes", "60"});
  resume_with([](auto& j) {
    auto& genes = j["state"]["population"][0]["genes"];
    genes.erase(genes.begin() + 10, genes.end());
  }, {"population[0].genes", "expected 60 genes, got 10"});
  resume_with([](auto& j) { j["state"]["generation"] = -1; }, {"state.generation"});
  resume_with([](auto& j) { j["state"]["population"][0]["genes"][3] = 7.5; }, {"population[0].genes[3]"});
  resume_with([](auto& j) { j["format"] = "jointly-ga-checkpoint-0"; }, {"not a jointly GA checkpoint"});
  resume_with([](auto& j) { j = nlohmann::json::array({1, 2}); }, {"not a jointly GA checkpoint"});
  // The untouched checkpoint still resumes.
  std::ofstream(checkpoint) << good.dump();
  EXPECT_EQ(run("evolve --resume --config " + config + " --out " + (dir / "r").string()).status, 0);
}

// Class 10: a command's outputs are all written or none; --out X.csv does not overwrite X.json.
TEST_F(Hardening, Class10CompareWritesBothOutputsOrNeither) {
  const std::string scenario = file("s.json", R"({"targets": [[0.3, -0.3, 0.8]], "max_cycles": 100})");
  fs::create_directory(dir / "cmp.csv");  // the CSV cannot be written
  expect_rejected("compare default --scenario " + scenario + " --out " + (dir / "cmp.json").string(), {"cmp.csv"});
  EXPECT_FALSE(fs::exists(dir / "cmp.json"));
  const CliResult r = run("compare default --scenario " + scenario + " --out " + (dir / "table.csv").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "table.json"))["rows"].size(), 1u);
  EXPECT_EQ(slurp(dir / "table.csv").rfind("name,episodes", 0), 0u);
}

// Class 11: temporaries of a killed run are cleaned up by a later one; a live one's are kept.
TEST_F(Hardening, Class11LeftOverTemporariesAreRemoved) {
  // 999999999 is above any Linux pid_max: no such process can be alive.
  const fs::path stale = dir / ".cmp.json.tmp999999999-0", live = dir / (".cmp.json.tmp" + std::to_string(::getpid()) + "-7");
  const fs::path older = dir / ".cmp.json.tmp999999998";  // as versions before the index named them
  std::ofstream(stale) << "half";
  std::ofstream(older) << "half";
  std::ofstream(live) << "busy";
  const std::string scenario = file("s.json", R"({"targets": [[0.3, -0.3, 0.8]], "max_cycles": 100})");
  ASSERT_EQ(run("compare default --scenario " + scenario + " --out " + (dir / "cmp.json").string()).status, 0);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(older));
  EXPECT_TRUE(fs::exists(live));
}

// Class 12: evolve checks that it can write its outputs before it evaluates anything.
TEST_F(Hardening, Class12AnUnwritableOutputFailsBeforeTheFirstGeneration) {
  const std::string config = file("c.json", R"({"scenario": {"targets": [[0.3, -0.3, 0.8]]}, "fitness": "energy"})");
  // /proc takes no new files, whoever runs the test; one line on stderr means no progress line came first.
  expect_rejected("evolve --config " + config + " --out /proc", {"/proc", "cannot write"});
  expect_rejected("reach --target 0.3 -0.3 0.8 --out /proc/episode.json", {"/proc", "cannot write"});
}

// Class 13: a profile's "urdf" is the robot unless --robot names another.
TEST_F(Hardening, Class13TheProfilesUrdfIsUsed) {
  file("arm.urdf", arm_urdf());
  const std::string profile = file("p.json", R"({"urdf": "arm.urdf", "hand": {"link": "tip"}})");
  EXPECT_EQ(json_of_run("robot --json --profile " + profile)["robot"], "arm");
  EXPECT_EQ(json_of_run("robot --json --profile " + profile)["joints"].size(), 2u);
  // --robot still wins when given.
  expect_rejected("robot --json --robot hrp2 --profile " + profile, {"p.json", "hand.link", "tip"});
}

// Class 14: a range error on the command line says the range in words.
TEST_F(Hardening, Class14RangesAreSaidInWords) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"reach --target 0 0 0 --max-cycles 0", "from 1 to 1000000"},
      {"reach --target 0 0 0 --max-cycles 4294967296", "from 1 to 1000000"},
      {"reach --target 0 0 0 --tolerance -1", "from 1e-09 to 1000"},
      {"compare default --threads 0", "from 1 to 256"},
      {"evolve --config x.json --pause-after -3", "from 1 to 100000"},
  };
  for (const auto& [args, words] : cases) {
    const CliResult r = run(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(words), std::string::npos) << args << ": " << r.err;
    EXPECT_LT(r.err.size(), 200u) << r.err;
  }
}

}  // namespace
}  // namespace jointly
