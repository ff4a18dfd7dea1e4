// `jointly tolerance`: the paper's failure experiment (section 5.1) as a command. For each number
// k of failed agents, trials with k random locked joints from a pool, each aiming at a target the
// reachability oracle has certified: the controller's outcome against the oracle's verdict with
// the same locked joints, summed up per k with a 95 % Wilson interval.
//
// Targets: drawn uniformly in the box of the test grid (x 0.15..0.45, y -0.45..0.05, z 0.05..1 m)
// and kept when the oracle certifies them with no failure, until there are --targets of them;
// trial t of every k aims at target t mod --targets, so that the k differ only by their failures.
// A trial whose target the oracle cannot certify with its failures counts among the trials but
// not among the oracle-reachable ones. The oracle is the stricter judge of balance: it wants the
// COM projection 1 cm inside the polygon, where the controller only falls outside it.
// Every random draw (targets, failure sets, the oracle's seeds) is made from --seed in trial
// order, a block of trials at a time, and trials.csv is written as each block finishes: the
// output depends neither on the threads nor on the block, and the memory is one block's.
//
// trials.csv also says, per trial, how far a locked joint moved (it should not) and which free
// joints (held legs included) ended on a limit: what a study of the misses needs.
#include "cli_common.hpp"
#include "progress.hpp"

#include <jointly/core/episode.hpp>
#include <jointly/core/error.hpp>
#include <jointly/fitness/reachability.hpp>
#include <jointly/fitness/scenario.hpp>
#include <jointly/robots/urdf.hpp>
#include <jointly/runs/commands.hpp>
#include <jointly/runs/output.hpp>
#include <jointly/runs/run_config.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <ostream>
#include <mutex>
#include <random>
#include <sstream>

namespace jointly {
namespace {

constexpr long long kMaxTrials = 1000000;  // per k

struct ToleranceCommand {
  RobotOptions robot;
  int targets = 50;
  std::string ks = "0,1,2,3,5,8,12";  // comma separated
  int trials = 100;
  std::uint64_t seed = 1;
  std::string alpha_file;
  std::string pool;  // comma separated
  std::string posture;
  std::string out;
  int threads = 2;
};

struct Setup {
  Robot robot;
  Eigen::VectorXd q0;
  Gains gains;
  std::vector<int> pool;
  std::vector<int> ks;  // numbers of failures, as --k lists them
};

struct Trial {
  int k = 0, index = 0;
  std::vector<int> failed;
  Vec3 target = Vec3::Zero();
  std::uint64_t oracle_seed = 0;
  // Results.
  Reachability oracle;
  Episode episode;
  double locked_motion = 0;  // largest |q - q0| of a locked joint over the episode
  std::vector<int> free_at_limit;  // free joints on a limit at the end of the episode
};

OracleOptions oracle_options(std::uint64_t seed) {
  OracleOptions o;
  o.seed = seed;
  return o;
}

// Every joint outside the held legs: they follow the feet, not the objectives.
std::vector<int> default_pool(const Setup& s) {
  const Controller c = stance_controller(s.robot, s.q0, s.gains);
  std::vector<int> pool;
  for (int i = 0; i < s.robot.model.size(); ++i)
    if (!c.holds.held[i]) pool.push_back(i);
  return pool;
}

// A progress bar on stderr over `total` units of work that may come in several blocks.
struct Progress {
  Progress(long total, std::string what) : bar(total), total(total), what(std::move(what)) {}
  ProgressBar bar;
  long done = 0, total;
  std::string what;
};

// Runs work(i) for i in [0, count) on `threads` threads, counting each on `progress`.
template <class Work>
void run_parallel(std::size_t count, int threads, Progress& progress, const Work& work) {
  std::mutex mutex;
  const long every = std::max<long>(1, progress.total / 100);
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        work(i);
        const std::lock_guard<std::mutex> lock(mutex);
        if (++progress.done % every == 0 || progress.done == progress.total)
          progress.bar.update(progress.done, progress.what + " " + std::to_string(progress.done) + "/" + std::to_string(progress.total));
      }
    });
  });
}

// The target bank: box samples the oracle certifies with no failure, in the order drawn.
std::vector<Vec3> certified_targets(const Setup& s, int count, int threads, std::mt19937_64& rng) {
  const Vec3 low(0.15, -0.45, 0.05), high(0.45, 0.05, 1.0);
  std::vector<Vec3> bank;
  for (int drawn = 0; static_cast<int>(bank.size()) < count;) {
    if (drawn >= 20 * count) throw InputError("tolerance: the oracle certified only " + std::to_string(bank.size()) +
                                              " of " + std::to_string(drawn) + " targets drawn in the box");
    const int batch = count - static_cast<int>(bank.size());  // the draws do not depend on the threads
    std::vector<Vec3> candidates(batch);
    std::vector<std::uint64_t> seeds(batch);
    for (int c = 0; c < batch; ++c) {
      for (int a = 0; a < 3; ++a) candidates[c][a] = std::uniform_real_distribution<double>(low[a], high[a])(rng);
      seeds[c] = rng();
    }
    std::vector<char> reachable(batch, 0);
    Progress progress(batch, "certifying targets");
    run_parallel(batch, threads, progress, [&](std::size_t c) {
      reachable[c] = certify_reachable(s.robot, s.q0, {}, candidates[c], oracle_options(seeds[c])).reachable;
    });
    progress.bar.finish();
    for (int c = 0; c < batch && static_cast<int>(bank.size()) < count; ++c)
      if (reachable[c]) bank.push_back(candidates[c]);
    drawn += batch;
  }
  return bank;
}

// The trials in order, every k's --trials, drawn from `rng` a block at a time: the draws are the
// same whatever the block size.
class TrialPlan {
 public:
  TrialPlan(const Setup& s, int trials_per_k, const std::vector<Vec3>& bank) : s_(s), trials_per_k_(trials_per_k), bank_(bank) {}

  // The next trials, at most `count`; none when every trial was drawn.
  std::vector<Trial> next(std::size_t count, std::mt19937_64& rng) {
    std::vector<Trial> trials;
    for (; trials.size() < count && k_index_ < s_.ks.size(); advance()) {
      Trial& trial = trials.emplace_back();
      trial.k = s_.ks[k_index_];
      trial.index = t_;
      std::vector<int> pool = s_.pool;  // the first k of a partial Fisher-Yates shuffle
      for (int i = 0; i < trial.k; ++i)
        std::swap(pool[i], pool[std::uniform_int_distribution<std::size_t>(i, pool.size() - 1)(rng)]);
      trial.failed.assign(pool.begin(), pool.begin() + trial.k);
      std::sort(trial.failed.begin(), trial.failed.end());
      trial.target = bank_[static_cast<std::size_t>(t_) % bank_.size()];
      trial.oracle_seed = rng();
    }
    return trials;
  }

 private:
  void advance() {
    if (++t_ < trials_per_k_) return;
    t_ = 0;
    ++k_index_;
  }

  const Setup& s_;
  int trials_per_k_;
  const std::vector<Vec3>& bank_;
  std::size_t k_index_ = 0;
  int t_ = 0;
};

void run_trial(const Setup& s, Trial& t) {
  const Model& model = s.robot.model;
  const Controller controller = stance_controller(s.robot, s.q0, s.gains, t.failed);
  Eigen::VectorXd last_q = s.q0;
  t.episode = run_episode(model, controller, s.q0, t.target, {}, [&](const CycleState& state) {
    last_q = state.kinematics.q;
    for (int j : t.failed) t.locked_motion = std::max(t.locked_motion, std::abs(last_q[j] - s.q0[j]));
  });
  for (int i = 0; i < model.size(); ++i) {
    const JointModel& j = model.joints[i];
    constexpr double kOnLimit = 1e-6;
    if (!controller.locked[i] && (last_q[i] - j.lower < kOnLimit || j.upper - last_q[i] < kOnLimit))
      t.free_at_limit.push_back(i);
  }
  t.oracle = certify_reachable(s.robot, s.q0, t.failed, t.target, oracle_options(t.oracle_seed));
}

std::string names(const Model& model, const std::vector<int>& joints) {
  std::string s;
  for (int j : joints) s += (s.empty() ? "" : ";") + model.joints[j].name;
  return s;
}

constexpr const char* kTrialsHeader =
    "k,trial,failed,target_x,target_y,target_z,oracle,oracle_distance,oracle_start,outcome,cycles,final_distance,"
    "vetoed_cycles,detours,locked_motion,free_at_limit\n";

// trials.csv's rows of `trials`.
std::string trial_rows(const Model& model, const std::vector<Trial>& trials) {
  std::ostringstream s;
  s.precision(10);
  // The targets to the last bit, so that `reach --target X Y Z --fail ...` replays a trial exactly
  // (neighbouring targets can end a centimetre apart).
  constexpr int kExact = std::numeric_limits<double>::max_digits10;
  for (const Trial& t : trials)
    s << t.k << ',' << t.index << ',' << names(model, t.failed) << ',' << std::setprecision(kExact) << t.target.x()
      << ',' << t.target.y() << ',' << t.target.z() << std::setprecision(10) << ','
      << (t.oracle.reachable ? "reachable" : "unknown") << ',' << t.oracle.check.hand_distance
      << ',' << start_kind_name(t.oracle.start_kind) << ',' << outcome_name(t.episode.outcome) << ',' << t.episode.cycles
      << ',' << t.episode.final_distance << ',' << t.episode.vetoed_cycles << ',' << t.episode.detours << ','
      << t.locked_motion << ','
      << names(model, t.free_at_limit) << '\n';
  return s.str();
}

struct Interval {
  double low, high;
};

// 95 % Wilson score interval of a proportion of `successes` among `n`.
Interval wilson_interval(int successes, int n) {
  if (n == 0) return {0, 1};
  constexpr double z = 1.959963984540054;
  const double p = static_cast<double>(successes) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z / (1 + z2n) * std::sqrt(p * (1 - p) / n + z2n / (4 * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

struct CurvePoint {
  int k = 0, trials = 0, reached = 0, oracle_reachable = 0, reached_among_reachable = 0, reached_unknown = 0, falls = 0;
  double share() const { return oracle_reachable ? static_cast<double>(reached_among_reachable) / oracle_reachable : NAN; }
};

// Adds the trials to the curve's points (one per k, in --k's order).
void add_to_curve(std::vector<CurvePoint>& curve, const std::vector<Trial>& trials) {
  for (const Trial& t : trials) {
    CurvePoint& p = *std::find_if(curve.begin(), curve.end(), [&](const CurvePoint& point) { return point.k == t.k; });
    const bool reached = t.episode.outcome == Outcome::reached;
    ++p.trials;
    p.reached += reached;
    p.oracle_reachable += t.oracle.reachable;
    p.reached_among_reachable += reached && t.oracle.reachable;
    p.reached_unknown += reached && !t.oracle.reachable;
    p.falls += t.episode.outcome == Outcome::fell;
  }
}

std::string curve_csv(const std::vector<CurvePoint>& curve) {
  std::ostringstream s;
  s.precision(10);
  s << "k,trials,reached,oracle_reachable,reached_among_reachable,share,wilson_low,wilson_high,reached_unknown,falls\n";
  for (const CurvePoint& p : curve) {
    const Interval w = wilson_interval(p.reached_among_reachable, p.oracle_reachable);
    s << p.k << ',' << p.trials << ',' << p.reached << ',' << p.oracle_reachable << ',' << p.reached_among_reachable << ',';
    if (p.oracle_reachable > 0) s << p.share();  // empty where no trial was certified: no share to give
    s << ',' << w.low << ',' << w.high << ',' << p.reached_unknown << ',' << p.falls << '\n';
  }
  return s.str();
}

void print_curve(const std::vector<CurvePoint>& curve) {
  std::cout << std::setw(4) << "k" << std::setw(8) << "trials" << std::setw(9) << "reached" << std::setw(11)
            << "certified" << std::setw(22) << "reached/certified" << std::setw(18) << "95 % interval" << std::setw(7)
            << "falls" << "\n";
  for (const CurvePoint& p : curve) {
    const Interval w = wilson_interval(p.reached_among_reachable, p.oracle_reachable);
    std::ostringstream share, interval;
    share << p.reached_among_reachable << "/" << p.oracle_reachable;
    if (p.oracle_reachable > 0) share << " (" << std::fixed << std::setprecision(1) << 100 * p.share() << " %)";
    interval << std::fixed << std::setprecision(1) << 100 * w.low << "-" << 100 * w.high << " %";
    std::cout << std::setw(4) << p.k << std::setw(8) << p.trials << std::setw(9) << p.reached << std::setw(11)
              << p.oracle_reachable << std::setw(22) << share.str() << std::setw(18) << interval.str() << std::setw(7)
              << p.falls << "\n";
  }
}

void run(const ToleranceCommand& c) {
  Setup s{load_robot(c.robot), {}, {}, {}, {}};
  s.q0 = posture(s.robot, c.posture.empty() ? s.robot.start_posture : c.posture, "--posture");
  s.gains = c.alpha_file.empty() ? s.robot.default_gains : read_gains(s.robot, c.alpha_file);
  s.pool = c.pool.empty() ? default_pool(s) : joint_indices(s.robot, comma_list(c.pool, "--pool"), "--pool");
  std::sort(s.pool.begin(), s.pool.end());
  s.pool.erase(std::unique(s.pool.begin(), s.pool.end()), s.pool.end());  // two names of one joint
  for (const std::string& item : comma_list(c.ks, "--k"))
    s.ks.push_back(static_cast<int>(parse_integer(item, "--k", 0, static_cast<long long>(s.pool.size()))));
  std::vector<int> sorted = s.ks;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) throw InputError("--k: '" + c.ks + "' names one k twice");
  const std::filesystem::path dir(c.out);
  if (!c.out.empty()) {  // before the work, not after it
    std::vector<std::string> inputs = input_files(c.robot);
    if (!c.alpha_file.empty()) inputs.push_back(c.alpha_file);
    check_outputs({(dir / "trials.csv").string(), (dir / "curve.csv").string()}, inputs);
    std::error_code ec;
    std::filesystem::create_directories(c.out, ec);
    if (ec) throw InputError("--out: " + c.out + ": cannot create the directory (" + ec.message() + ")");
  }

  const long total = static_cast<long>(s.ks.size()) * c.trials;
  std::cerr << "tolerance: " << s.ks.size() << " k x " << c.trials << " trials = " << total
            << " episodes, each judged by an oracle run, on " << c.threads << " threads"
            << (c.out.empty() ? "" : "; trials.csv is written as they finish") << "\n";
  std::mt19937_64 rng(c.seed);
  const std::vector<Vec3> bank = certified_targets(s, c.targets, c.threads, rng);
  std::vector<CurvePoint> curve;
  for (int k : s.ks) curve.push_back({.k = k});
  // A block of trials at a time: the memory is one block's, whatever --trials asks.
  const auto run_trials = [&](std::ostream* rows) {
    constexpr std::size_t kTrialsPerBlock = 4096;
    TrialPlan plan(s, c.trials, bank);
    Progress progress(total, "trials");
    for (std::vector<Trial> block = plan.next(kTrialsPerBlock, rng); !block.empty(); block = plan.next(kTrialsPerBlock, rng)) {
      run_parallel(block.size(), c.threads, progress, [&](std::size_t i) { run_trial(s, block[i]); });
      if (rows) *rows << trial_rows(s.robot.model, block);
      add_to_curve(curve, block);
    }
    progress.bar.finish();
  };
  if (c.out.empty()) {
    run_trials(nullptr);
  } else {
    stream_file_atomically((dir / "trials.csv").string(), [&](std::ostream& rows) {
      rows << kTrialsHeader;
      run_trials(&rows);
    });
    write_file_atomically((dir / "curve.csv").string(), curve_csv(curve));
  }
  print_curve(curve);
}

}  // namespace

void add_tolerance_command(CLI::App& app) {
  auto options = std::make_shared<ToleranceCommand>();
  CLI::App* cmd = app.add_subcommand(
      "tolerance",
      "Failure experiment: per number k of locked agents, random failure sets and oracle-certified targets; the "
      "controller's success among the targets the oracle (jointly certify) reaches with the same failures");
  add_robot_options(*cmd, options->robot);
  cmd->add_option("--targets", options->targets, "certified targets (trial t aims at target t mod N)")
      ->capture_default_str()->check(integer_from(1, kMaxTargets));
  cmd->add_option("--k", options->ks, "numbers of failed agents (comma separated, each at most the pool's size)")
      ->capture_default_str();
  cmd->add_option("--trials", options->trials, "trials per k")->capture_default_str()->check(integer_from(1, kMaxTrials));
  cmd->add_option("--seed", options->seed, "seed of every random draw")->capture_default_str()->check(integer_from(0, kMaxSeed));
  cmd->add_option("--alpha", options->alpha_file, "gains file (default: the profile's gains)");
  cmd->add_option("--pool", options->pool, "joints that may fail (comma separated; default: every joint outside the held legs)");
  cmd->add_option("--posture", options->posture, "start posture (default: the profile's)");
  cmd->add_option("--out", options->out, "write DIR/trials.csv and DIR/curve.csv");
  cmd->add_option("--threads", options->threads, "threads")->capture_default_str()->check(integer_from(1, kMaxThreads));
  cmd->callback([options] { run(*options); });
}

}  // namespace jointly
