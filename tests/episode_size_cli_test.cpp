// Episode files and their size limit (runs/episode_file.hpp, kMaxEpisodeBytes): reach refuses up
// front a --max-cycles whose file view could not read, saying the size and the largest that fits;
// the default and a slow hand-speed episode fit; reach streams its trace into the file rather
// than holding it as a JSON document; and view reads an episode longer than the general JSON
// limit allows, keeping a sample of its cycles, in memory about the file's size.
#include <jointly/runs/episode_file.hpp>

#include "support/cli_fixture.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fcntl.h>
#include <numbers>
#include <regex>
#include <sstream>
#include <sys/resource.h>
#include <sys/wait.h>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

// The chest circle sampled into `n` waypoints.
std::string circle_task(int n) {
  std::ostringstream s;
  s.precision(17);
  s << R"({"curve": {"circle": {"centre": [0.3, -0.2, 0.9], "normal": [1, 0, 0], "radius": 0.1}, "spacing": )"
    << 2 * std::numbers::pi * 0.1 / (n - 1) * (1 + 1e-6) << "}}";
  return s.str();
}

// Six times round a circle of 40 points, sampled every 2 mm: at 0.012 m/s longer than 60,000
// cycles.
std::string loops_task() {
  std::ostringstream s;
  s.precision(17);
  s << R"({"curve": {"polyline": [)";
  for (int k = 0; k <= 6 * 40; ++k) {
    const double t = 2 * std::numbers::pi * k / 40;
    s << (k > 0 ? ", " : "") << "[0.3, " << -0.2 - 0.1 * std::sin(t) << ", " << 0.9 + 0.1 * std::cos(t) << "]";
  }
  s << R"(], "spacing": 0.002}})";
  return s.str();
}

// Under AddressSanitizer a process's resident set holds the sanitizer's shadow memory and the
// quarantine of freed blocks besides the program's own: the peak-memory bounds hold for the
// program, so they are checked where it runs alone (every other assertion runs in both builds).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kPeakMemoryIsTheProgramsOwn = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kPeakMemoryIsTheProgramsOwn = false;
#else
constexpr bool kPeakMemoryIsTheProgramsOwn = true;
#endif
#else
constexpr bool kPeakMemoryIsTheProgramsOwn = true;
#endif

class EpisodeSizeCli : public testing::CliFixture {
 protected:
  struct Measured {
    CliResult result;
    long peak_kib = 0;  // the largest resident set of the run
  };
  // run(), with the process's peak memory (wait4): `args` split at spaces.
  Measured run_measured(const std::string& args) const {
    std::vector<std::string> words = {JOINTLY_CLI};
    std::istringstream in(args);
    for (std::string w; in >> w;) words.push_back(w);
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::dup2(::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 1);
      ::dup2(::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 2);
      ::dup2(::open("/dev/null", O_RDONLY), 0);
      ::execv(JOINTLY_CLI, argv.data());
      ::_exit(127);
    }
    int status = 0;
    rusage usage{};
    ::wait4(pid, &status, 0, &usage);
    return {{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)}, usage.ru_maxrss};
  }
};

std::string mebibytes(std::size_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

TEST_F(EpisodeSizeCli, AMaxCyclesWhoseFileViewCouldNotReadIsRefusedUpFront) {
  const std::string task = file("circle.json", circle_task(2000)), out = (dir / "e.json").string();
  expect_rejected("reach --task " + task + " --max-cycles 1000000 --out " + out,
                  {"--max-cycles 1000000", "MiB", mebibytes(kMaxEpisodeBytes), "jointly view", "the largest --max-cycles that fits is"});
  EXPECT_FALSE(fs::exists(out));
  const CliResult refused = run("reach --task " + task + " --max-cycles 1000000 --out " + out);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(refused.err, m, std::regex("up to ([0-9]+) MiB.*fits is ([0-9]+)"))) << refused.err;
  const long long needed = std::stoll(m[1]), fits = std::stoll(m[2]);
  // The two numbers agree: fits + 1 records take about the limit, 1,000,001 about `needed`.
  EXPECT_NEAR(static_cast<double>(needed), (kMaxEpisodeBytes >> 20) * 1000001.0 / static_cast<double>(fits + 1), 0.01 * needed);
  // HRP-2's record, its 30 joints and 31 bodies and a dozen other numbers, is some 3.5 kB at its
  // widest: the limit holds tens of thousands of cycles, not hundreds of thousands.
  EXPECT_GT(fits, 30000);
  EXPECT_LT(fits, 100000);
  // The largest that fits runs (the hand reaches the circle's end long before), one more does not.
  EXPECT_EQ(run("reach --task " + task + " --max-cycles " + std::to_string(fits) + " --out " + out).status, 0);
  EXPECT_TRUE(fs::exists(out));
  fs::remove(out);
  expect_rejected("reach --task " + task + " --max-cycles " + std::to_string(fits + 1) + " --out " + out,
                  {"--max-cycles " + std::to_string(fits + 1), "fits is " + std::to_string(fits)});
  EXPECT_FALSE(fs::exists(out));
  // Without --out nothing is written, and nothing is refused.
  EXPECT_EQ(run("reach --task " + task + " --max-cycles 1000000 --json").status, 0);
}

TEST_F(EpisodeSizeCli, TheDefaultMaxCyclesAndASlowHandSpeedEpisodeFit) {
  // The widest files: the longest task (10,000 waypoints, an obstacle) under distributed speed
  // control, where every record has every agent's coefficient. The speed is quick, so the
  // episodes end early: what is tested is the check before them.
  const std::string task = file("long.json", R"({"curve": {"circle": {"centre": [0.3, -0.2, 0.9], "normal": [1, 0, 0], "radius": 0.1},)"
                                             R"( "spacing": 0.0000629}, "obstacles": [{"kind": "sphere", "centre": [0.6, 0.4, 0.5], "radius": 0.05}]})");
  const std::string out = (dir / "e.json").string();
  const CliResult r = run("reach --task " + task + " --speed 0.5 --speed-mode distributed --out " + out);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(run("reach --task " + task + " --speed 0.5 --speed-mode distributed --max-cycles 20000 --out " + out).status, 0);
}

TEST_F(EpisodeSizeCli, ReachStreamsItsTraceIntoTheFile) {
  // A slow hand-speed episode of some 14,000 cycles: its file is tens of megabytes; held as a
  // JSON document its trace took some ten times that.
  const std::string task = file("circle.json", circle_task(2000));
  const std::string args = "reach --task " + task + " --speed 0.015 --speed-mode distributed --out " + (dir / "e.json").string();
  const Measured one = run_measured(args + " --max-cycles 1");
  const Measured slow = run_measured(args + " --max-cycles 20000");
  ASSERT_EQ(slow.result.status, 0) << slow.result.err;
  const auto size = fs::file_size(dir / "e.json");
  EXPECT_GT(size, std::size_t{30} << 20);
  EXPECT_TRUE(nlohmann::json::accept(slurp(dir / "e.json")));
  // What the episode adds to the run's memory is its records, not their text.
  if (kPeakMemoryIsTheProgramsOwn) {
    EXPECT_LT(slow.peak_kib - one.peak_kib, static_cast<long>(size / 2 / 1024))
        << slow.peak_kib << " KiB against " << one.peak_kib << " for one cycle, for a file of " << size << " bytes";
  }
}

TEST_F(EpisodeSizeCli, ViewReadsAnEpisodeLargerThanTheGeneralJsonLimitInAboutItsSize) {
  const std::string episode = (dir / "long.json").string(), page = (dir / "long.html").string();
  const CliResult r = run("reach --task " + file("loops.json", loops_task()) +
                          " --speed 0.012 --speed-mode distributed --max-cycles 23000 --out " + episode);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto size = fs::file_size(episode);
  ASSERT_GT(size, kMaxJsonBytes);  // what view read with the general JSON limit
  const std::string short_episode = (dir / "short.json").string();
  ASSERT_EQ(run("reach --target 0.25 -0.15 0.05 --max-cycles 40 --out " + short_episode).status, 0);
  const Measured small = run_measured("view " + short_episode + " --out " + (dir / "short.html").string());
  if (small.result.err.find("scripts/setup") != std::string::npos) GTEST_SKIP() << "three.js is not in its cache: run scripts/setup";
  const Measured v = run_measured("view " + episode + " --out " + page);
  ASSERT_EQ(v.result.status, 0) << v.result.err;
  // The file's text is held and its records are read from it one at a time: what the episode adds
  // to view's memory is about the file's size, where a JSON document of the records took about
  // three times that.
  if (kPeakMemoryIsTheProgramsOwn) {
    EXPECT_LT(v.peak_kib - small.peak_kib, static_cast<long>(3 * size / 2 / 1024))
        << v.peak_kib << " KiB against " << small.peak_kib << " for a short episode, for a file of " << size << " bytes";
  }
  const std::string text = slurp(page);
  const std::string open = "<script type=\"application/json\" id=\"episodes\">";
  const std::size_t at = text.find(open) + open.size();
  const nlohmann::json shown = nlohmann::json::parse(text.substr(at, text.find("</script>", at) - at))["episodes"][0];
  EXPECT_EQ(shown["records"], 23001);
  ASSERT_EQ(shown["frames"]["cycle"].size(), 5000u);
  EXPECT_EQ(shown["frames"]["cycle"].front(), 0);
  EXPECT_EQ(shown["frames"]["cycle"].back(), 23000);
  EXPECT_EQ(shown["frames"]["bodies"].size(), 5000u);
  EXPECT_EQ(shown["series"]["hand_speed"].size(), 5000u);
}

TEST_F(EpisodeSizeCli, AnEpisodeFileOverTheLimitIsRefusedUnread) {
  const fs::path big = dir / "big.json";
  std::ofstream(big) << "{}";
  fs::resize_file(big, kMaxEpisodeBytes + 1);  // sparse: nothing is stored
  const std::string page = (dir / "big.html").string();
  expect_rejected("view " + big.string() + " --out " + page, {"big.json", "larger than the limit of " + mebibytes(kMaxEpisodeBytes)});
  EXPECT_FALSE(fs::exists(page));
}

}  // namespace
}  // namespace jointly
