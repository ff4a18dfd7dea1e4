// Episode files and their size limit (runs/episode_file.hpp, kMaxEpisodeBytes): reach refuses up
// front a --max-cycles whose file view could not read, saying the size and the largest that fits;
// the default and a slow hand-speed episode fit; reach streams its trace into the file rather
// than holding it as a JSON document; and view refuses a file over the limit.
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
  EXPECT_LT(slow.peak_kib - one.peak_kib, static_cast<long>(size / 2 / 1024))
      << slow.peak_kib << " KiB against " << one.peak_kib << " for one cycle, for a file of " << size << " bytes";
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
