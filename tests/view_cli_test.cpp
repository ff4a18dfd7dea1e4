// `jointly view`: the page it writes holds the episode and three.js and refers to nothing outside
// itself; bad episodes get one line, exit status 2 and no page. (tests/browser/viewer_test.mjs
// opens the page in Chromium.)
#include "support/cli_fixture.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CliResult;

class ViewCli : public testing::CliFixture {
 protected:
  std::string episode_file = (dir / "episode.json").string();
  std::string page_file = (dir / "episode.html").string();

  void SetUp() override {
    CliFixture::SetUp();
    // A short episode: every key reach writes, in a page small enough to read back quickly.
    const CliResult r = run("reach --target 0.25 -0.15 0.05 --max-cycles 40 --out " + episode_file);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  json episode() const { return json::parse(slurp(episode_file)); }

  // The episode changed by `edit`, viewed: rejected with every word of `mentions`, no page.
  template <class Edit>
  void expect_refused(Edit edit, const std::vector<std::string>& mentions) {
    json e = episode();
    edit(e);
    const std::string bad = file("bad.json", e.dump());
    expect_rejected("view " + bad + " --out " + page_file, mentions);
    EXPECT_FALSE(fs::exists(page_file));
  }
  bool three_available() const {
    return run("view " + episode_file + " --out " + (dir / "probe.html").string()).err.find("scripts/setup") == std::string::npos;
  }
};

// The text between `open` and the next "</script>".
std::string script_body(const std::string& page, const std::string& open) {
  const std::size_t start = page.find(open);
  if (start == std::string::npos) return "";
  const std::size_t body = start + open.size();
  return page.substr(body, page.find("</script>", body) - body);
}

std::string base64_decoded(const std::string& text) {
  const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned word = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    word = word << 6 | static_cast<unsigned>(digits.find(c));
    if ((bits += 6) >= 8) out.push_back(static_cast<char>((word >> (bits -= 8)) & 0xff));
  }
  return out;
}

// Area centroid of a simple polygon (shoelace), the oracle for the support polygon's centre.
std::pair<double, double> area_centroid(const json& vertices) {
  double area = 0, cx = 0, cy = 0;
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    const json &a = vertices[k], &b = vertices[(k + 1) % vertices.size()];
    const double cross = a[0].get<double>() * b[1].get<double>() - b[0].get<double>() * a[1].get<double>();
    area += cross / 2;
    cx += (a[0].get<double>() + b[0].get<double>()) * cross;
    cy += (a[1].get<double>() + b[1].get<double>()) * cross;
  }
  return {cx / (6 * area), cy / (6 * area)};
}

TEST_F(ViewCli, ReachWritesTheSupportPolygonsCentre) {
  const json e = episode();
  ASSERT_GE(e["support_polygon"].size(), 3u);
  const auto [x, y] = area_centroid(e["support_polygon"]);
  EXPECT_NEAR(e["support_centre"][0].get<double>(), x, 1e-9);
  EXPECT_NEAR(e["support_centre"][1].get<double>(), y, 1e-9);
}

TEST_F(ViewCli, ThePageHoldsTheEpisodeAndThreeJsAndRefersToNothingOutside) {
  if (!three_available()) GTEST_SKIP() << "three.js is not in its cache: run scripts/setup";
  const CliResult r = run("view " + episode_file);  // the default page: the episode's path with .html
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string page = slurp(page_file);
  EXPECT_EQ(page.find("://"), std::string::npos) << "the page names a URL";

  const json imports = json::parse(script_body(page, "<script type=\"importmap\">"))["imports"];
  for (const char* name : {"three", "three/build/three.core.js", "three/addons/controls/OrbitControls.js"})
    EXPECT_EQ(imports.value(name, "").rfind("data:text/javascript;base64,", 0), 0u) << name;
  const std::string controls = base64_decoded(imports["three/addons/controls/OrbitControls.js"].get<std::string>().substr(28));
  EXPECT_NE(controls.find("class OrbitControls"), std::string::npos);
  EXPECT_NE(controls.find("from 'three'"), std::string::npos);

  const json view = json::parse(script_body(page, "<script type=\"application/json\" id=\"episodes\">"))["episodes"][0];
  const json e = episode();
  ASSERT_EQ(view["frames"]["hand"].size(), e["trace"].size());
  for (std::size_t k = 0; k < e["trace"].size(); ++k) {
    const json &cycle = e["trace"][k], &bodies = view["frames"]["bodies"][k];
    ASSERT_EQ(bodies.size(), 3 * cycle["bodies"].size());
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(view["frames"]["hand"][k][c].get<double>(), cycle["hand"][c].get<double>(), 5e-6);
      EXPECT_NEAR(view["frames"]["com"][k][c].get<double>(), cycle["com"][c].get<double>(), 5e-6);
      EXPECT_NEAR(bodies[3 * 30 + c].get<double>(), cycle["bodies"][30][c].get<double>(), 5e-6);
    }
    for (const char* key : {"gamma", "target_distance", "support_margin", "com_distance"})
      EXPECT_NEAR(view["series"][key][k].get<double>(), cycle[key].get<double>(), 5e-7) << key;
  }
  EXPECT_EQ(view["parents"], e["skeleton"]["parents"]);
  EXPECT_EQ(view["outcome"], e["outcome"]);
}

TEST_F(ViewCli, ExtrasOfATaskReachThePageUnknownKeysDoNot) {
  if (!three_available()) GTEST_SKIP() << "three.js is not in its cache: run scripts/setup";
  json e = episode();
  e["task"] = {{"waypoints", {{0.3, -0.2, 0.5}, {0.25, -0.15, 0.05}}}, {"switch_radius", 0.02}};
  for (std::size_t k = 0; k < e["trace"].size(); ++k) {
    e["trace"][k]["hand_speed"] = 0.001 * static_cast<double>(k);
    e["trace"][k]["active_waypoint"] = k < 20 ? 0 : 1;
    e["trace"][k]["note"] = "not a number";
  }
  const std::string task_file = file("task.json", e.dump());
  const CliResult r = run("view " + task_file + " --out " + page_file);
  ASSERT_EQ(r.status, 0) << r.err;
  const json view = json::parse(script_body(slurp(page_file), "<script type=\"application/json\" id=\"episodes\">"))["episodes"][0];
  EXPECT_EQ(view["waypoints"], e["task"]["waypoints"]);
  EXPECT_EQ(view["series"]["active_waypoint"][25], 1);
  EXPECT_NEAR(view["series"]["hand_speed"][30].get<double>(), 0.03, 1e-12);
  EXPECT_FALSE(view["series"].contains("note"));
}

TEST_F(ViewCli, SeveralEpisodesShareOnePage) {
  if (!three_available()) GTEST_SKIP() << "three.js is not in its cache: run scripts/setup";
  const std::string longer = (dir / "longer.json").string();
  ASSERT_EQ(run("reach --target 0.25 -0.15 0.05 --max-cycles 60 --out " + longer).status, 0);
  expect_rejected("view " + episode_file + " " + longer, {"--out", "more than one episode"});
  const CliResult r = run("view " + episode_file + " " + longer + " --out " + page_file);
  ASSERT_EQ(r.status, 0) << r.err;
  const json episodes = json::parse(script_body(slurp(page_file), "<script type=\"application/json\" id=\"episodes\">"))["episodes"];
  ASSERT_EQ(episodes.size(), 2u);
  EXPECT_EQ(episodes[0]["source"], "episode.json");
  EXPECT_EQ(episodes[1]["source"], "longer.json");
  EXPECT_EQ(episodes[0]["frames"]["hand"].size(), 41u);
  EXPECT_EQ(episodes[1]["frames"]["hand"].size(), 61u);
}

// A long episode: the reach's records over and over, 6,001 of them, on a skeleton of one body so
// that the file stays small; each record's target_distance is its index in thousandths.
json long_episode(json e) {
  const json short_trace = e["trace"];
  e["skeleton"] = {{"bodies", {"root"}}, {"parents", {-1}}};
  e["joints"] = json::array();
  e["trace"] = json::array();
  for (int k = 0; k < 6001; ++k) {
    json cycle = short_trace[static_cast<std::size_t>(k) % short_trace.size()];
    cycle["q"] = json::array();
    cycle["bodies"] = json::array({cycle["hand"]});  // a list of one point ({x} alone may copy x)
    cycle["target_distance"] = 0.001 * k;
    e["trace"].push_back(cycle);
  }
  return e;
}

TEST_F(ViewCli, ALongEpisodesPageHoldsAnEvenSampleOfItsCyclesAndEveryRecordIsChecked) {
  const json e = long_episode(episode());
  // The sample: 5,000 frames, frame k the record floor(k 6000 / 4999).
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < 5000; ++k) kept.push_back(k * 6000 / 4999);
  std::size_t left_out = 0;
  while (std::find(kept.begin(), kept.end(), left_out) != kept.end()) ++left_out;
  // A record the page leaves out is checked all the same.
  json bad = e;
  bad["trace"][left_out]["bodies"] = json::array();
  expect_rejected("view " + file("bad.json", bad.dump()) + " --out " + page_file,
                  {"bad.json", "trace[" + std::to_string(left_out) + "].bodies", "0 entries"});
  EXPECT_FALSE(fs::exists(page_file));

  if (!three_available()) GTEST_SKIP() << "three.js is not in its cache: run scripts/setup";
  const CliResult r = run("view " + file("long.json", e.dump()) + " --out " + page_file);
  ASSERT_EQ(r.status, 0) << r.err;
  const json view = json::parse(script_body(slurp(page_file), "<script type=\"application/json\" id=\"episodes\">"))["episodes"][0];
  EXPECT_EQ(view["records"], 6001);
  ASSERT_EQ(view["frames"]["cycle"].size(), kept.size());
  ASSERT_EQ(view["series"]["target_distance"].size(), kept.size());
  ASSERT_EQ(view["frames"]["bodies"].size(), kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    ASSERT_EQ(view["frames"]["cycle"][k], kept[k]) << "frame " << k;
    ASSERT_NEAR(view["series"]["target_distance"][k].get<double>(), 0.001 * static_cast<double>(kept[k]), 1e-12) << "frame " << k;
    ASSERT_NEAR(view["frames"]["hand"][k][0].get<double>(), e["trace"][kept[k]]["hand"][0].get<double>(), 5e-6);
  }
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), 6000u);  // the first and the last are among them
  // A short episode's frames are every record, in order.
  ASSERT_EQ(run("view " + episode_file + " --out " + page_file).status, 0);
  const json short_view = json::parse(script_body(slurp(page_file), "<script type=\"application/json\" id=\"episodes\">"))["episodes"][0];
  ASSERT_EQ(short_view["frames"]["cycle"].size(), 41u);
  for (std::size_t k = 0; k < 41; ++k) EXPECT_EQ(short_view["frames"]["cycle"][k], k);
}

TEST_F(ViewCli, AFileThatIsNotAnEpisodeIsRefused) {
  expect_rejected("view " + file("broken.json", "{\"trace\": [") + " --out " + page_file, {"broken.json"});
  expect_rejected("view " + file("other.json", "{\"gains\": {}}") + " --out " + page_file, {"other.json", "trace", "missing"});
  EXPECT_FALSE(fs::exists(page_file));
  for (const char* key : {"trace", "skeleton", "joints"})
    expect_refused([&](json& e) { e.erase(key); }, {"bad.json", key, "missing"});
}

TEST_F(ViewCli, ATraceWhoseLengthsDisagreeIsRefused) {
  expect_refused([](json& e) { e["trace"][3]["bodies"].erase(0); }, {"bad.json", "trace[3].bodies", "30 entries", "31"});
  expect_refused([](json& e) { e["trace"][2]["q"].erase(0); }, {"bad.json", "trace[2].q", "29 entries", "30"});
  expect_refused([](json& e) { e["skeleton"]["parents"].erase(0); }, {"bad.json", "skeleton.parents", "30 entries"});
  expect_refused([](json& e) { e["trace"][5].erase("hand"); }, {"bad.json", "trace[5].hand", "missing"});
  expect_refused([](json& e) { e["trace"][1]["bodies"][4] = {0.1, "x", 0.2}; }, {"bad.json", "trace[1].bodies[4][1]"});
  expect_refused([](json& e) { e["trace"] = json::array(); }, {"bad.json", "trace", "no cycle"});
  expect_refused([](json& e) { e["task"] = {{"waypoints", {{0.1, 0.2}}}}; }, {"bad.json", "task.waypoints[0]"});
}

TEST_F(ViewCli, AMissingThreeJsCacheSaysToRunSetup) {
  const char* before = std::getenv("JOINTLY_THREE_DIR");
  const std::string saved = before != nullptr ? before : "";
  ::setenv("JOINTLY_THREE_DIR", (dir / "no-three").c_str(), 1);
  const CliResult r = run("view " + episode_file + " --out " + page_file);
  if (before != nullptr) ::setenv("JOINTLY_THREE_DIR", saved.c_str(), 1);
  else ::unsetenv("JOINTLY_THREE_DIR");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const char* word : {"three.js", "no-three", "JOINTLY_THREE_DIR", "scripts/setup"})
    EXPECT_NE(r.err.find(word), std::string::npos) << word << " not in " << r.err;
  EXPECT_FALSE(fs::exists(page_file));
}

}  // namespace
}  // namespace jointly
