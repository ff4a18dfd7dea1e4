// `jointly study`: a grid of evolution runs (fitness kinds x optimisers x seeds) on one base run
// config, each run as `evolve` makes it in DIR/<group>/seed-<S>/, then summarised over the seeds:
// DIR/runs.csv, DIR/summary.csv (median and quartiles per group and metric), DIR/mann_whitney.csv
// (the two-sided U test between every two groups, per metric) and the same as printed tables.
// The study config is read by jointly/runs/study_config.hpp.
#include "cli_common.hpp"
#include "evolution.hpp"
#include "progress.hpp"

#include <jointly/core/error.hpp>
#include <jointly/evolve/statistics.hpp>
#include <jointly/runs/commands.hpp>
#include <jointly/runs/output.hpp>
#include <jointly/runs/study_config.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

namespace jointly {
namespace {

namespace fs = std::filesystem;

struct StudyCommand {
  std::string config_file;
  std::optional<int> threads;
  std::string out;
  bool resume = false;
};

// A list of at least one element; `at` names it.
const Json& nonempty_list(const Json& value, const std::string& at, std::string_view what) {
  const Json& list = array(value, at, what);
  if (list.empty()) throw InputError(at + ": an empty list; expected at least one of " + std::string(what));
  return list;
}

std::vector<FitnessKind> read_fitness_kinds(const Json& json, const std::string& where) {
  const std::string at = key_path(where, "fitness");
  std::vector<FitnessKind> kinds;
  const Json& list = nonempty_list(required(json, "fitness", where), at, "fitness kinds");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string item = at + "[" + std::to_string(k) + "]";
    const FitnessKind kind = fitness_kind(text(list[k], item), item);
    if (std::find(kinds.begin(), kinds.end(), kind) != kinds.end())
      throw InputError(item + ": '" + std::string(fitness_name(kind)) + "' is listed twice");
    kinds.push_back(kind);
  }
  return kinds;
}

std::vector<std::uint64_t> read_seeds(const Json& json, const std::string& where) {
  const std::string at = key_path(where, "seeds");
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  const Json& list = nonempty_list(required(json, "seeds", where), at, "seeds");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string item = at + "[" + std::to_string(k) + "]";
    const auto seed = static_cast<std::uint64_t>(integer_within(list[k], item, 0, kMaxSeed));
    if (!seen.insert(seed).second) throw InputError(item + ": seed " + std::to_string(seed) + " is listed twice");
    seeds.push_back(seed);
  }
  return seeds;
}

std::string default_label(const RunConfig& c) {
  std::string label = c.optimizer == "ga" ? "ga" : c.optimizer + "-" + (c.optimizer == "pagmo" ? c.pagmo.algorithm : c.nlopt.algorithm);
  return c.polish.empty() ? label : label + "-" + c.polish;
}

// The label names folders: letters, digits, '-', '_' and '.', not first.
std::string checked_label(const std::string& label, const std::string& at) {
  const bool ok = !label.empty() && label.front() != '.' && label.size() <= 64 &&
                  label.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_.") == std::string::npos;
  if (!ok) throw InputError(at + ": '" + label + "' is not a folder name (up to 64 letters, digits, '-', '_', '.')");
  return label;
}

struct OptimizerChoice {
  std::string label;
  Json optimizer;  // as a run config's "optimizer"
};

// The base run config as JSON, where messages name it, and the directory its paths start from.
struct Base {
  Json json;
  std::string where, dir;
};

std::vector<OptimizerChoice> read_optimizers(const Json& json, const std::string& where, const Base& base) {
  if (!json.contains("optimizers")) {
    const Json optimizer = base.json.value("optimizer", Json{{"name", "ga"}});
    RunConfig c;
    read_optimizer(optimizer, key_path(base.where, "optimizer"), c);
    return {{default_label(c), optimizer}};
  }
  const std::string at = key_path(where, "optimizers");
  const Json& list = nonempty_list(json["optimizers"], at, "optimizer objects");
  std::vector<OptimizerChoice> choices;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string item = at + "[" + std::to_string(k) + "]";
    Json optimizer = list[k];
    if (!optimizer.is_object()) throw InputError(item + ": expected an optimizer object, got " + shown(optimizer));
    std::optional<std::string> label;
    if (optimizer.contains("label")) label = checked_label(text(optimizer["label"], key_path(item, "label")), key_path(item, "label"));
    optimizer.erase("label");
    RunConfig c;
    read_optimizer(optimizer, item, c);
    choices.push_back({label ? *label : default_label(c), optimizer});
    for (std::size_t j = 0; j + 1 < choices.size(); ++j)
      if (choices[j].label == choices.back().label)
        throw InputError(item + ": the same label '" + choices.back().label + "' as optimizers[" + std::to_string(j) +
                         "] (give one a \"label\")");
  }
  return choices;
}

Base read_base(const Json& json, const std::string& where, const std::string& dir) {
  const Json& base = required(json, "base", where);
  const std::string at = key_path(where, "base");
  if (base.is_string()) {
    const std::string file = relative_to(dir, text(base, at));
    return {read_json_file(file), file, fs::path(file).parent_path().string()};
  }
  if (!base.is_object()) throw InputError(at + ": expected a run config (an object) or its file, got " + shown(base));
  return {base, at, dir};
}

// A file named in the study (relative to `dir`) as the base names its files: relative to the
// base's directory.
std::string named_from_base(const Base& base, const std::string& name, const std::string& dir) {
  const fs::path file = relative_to(dir, name);
  fs::path from_base = file.lexically_relative(fs::path(base.dir).lexically_normal());
  if (from_base.empty()) from_base = fs::absolute(file);
  return from_base.generic_string();
}

// The base with its scenario inlined and judged on `heldout` (a file, relative to `dir`).
void judge_on(Base& base, const std::string& heldout, const std::string& dir) {
  read_json_file(relative_to(dir, heldout));  // it must be there: the runs read it only once they have trained
  Json& scenario = base.json["scenario"];
  if (scenario.is_string()) scenario = read_json_file(relative_to(base.dir, scenario.get<std::string>()));
  if (!scenario.is_object()) return;  // the base's own parse names it
  scenario["heldout"] = named_from_base(base, heldout, dir);
}

}  // namespace

Study read_study(const std::string& path) {
  const Json json = read_json_file(path);
  const std::string dir = fs::path(path).parent_path().string();
  require_object(json, path, {"base", "fitness", "optimizers", "seeds", "scenario", "heldout", "output", "threads"});
  Base base = read_base(json, path, dir);
  if (!base.json.is_object()) throw InputError(base.where + ": expected a run config (an object), got " + shown(base.json));
  const std::vector<FitnessKind> kinds = read_fitness_kinds(json, path);
  const std::vector<OptimizerChoice> optimizers = read_optimizers(json, path, base);
  const std::vector<std::uint64_t> seeds = read_seeds(json, path);
  if (json.contains("scenario"))
    base.json["scenario"] = named_from_base(base, text(json["scenario"], key_path(path, "scenario")), dir);
  if (json.contains("heldout")) judge_on(base, text(json["heldout"], key_path(path, "heldout")), dir);
  Study study;
  if (json.contains("output")) study.output = text(json["output"], key_path(path, "output"));
  if (json.contains("threads")) study.threads = static_cast<int>(integer_within(json["threads"], key_path(path, "threads"), 1, kMaxThreads));
  if (kinds.size() * optimizers.size() * seeds.size() > kMaxStudyRuns)
    throw InputError(path + ": " + std::to_string(kinds.size() * optimizers.size() * seeds.size()) + " runs (fitness kinds x " +
                     "optimizers x seeds); a study makes at most " + std::to_string(kMaxStudyRuns));
  study.inputs = {path};
  if (json["base"].is_string()) study.inputs.push_back(base.where);
  for (FitnessKind kind : kinds)
    for (const OptimizerChoice& o : optimizers) {
      const std::string group = std::string(fitness_name(kind)) + "-" + o.label;
      study.groups.push_back(group);
      // The group's runs differ only by their seed: the config is read once.
      Json run = base.json;
      run["fitness"] = fitness_name(kind);
      run["optimizer"] = o.optimizer;
      run["seed"] = seeds.front();
      const RunConfig config = parse_run_config(run, base.where, base.dir);
      study.inputs.insert(study.inputs.end(), config.inputs.begin(), config.inputs.end());
      for (std::uint64_t seed : seeds) {
        study.runs.push_back({group, o.label, kind, config});
        study.runs.back().config.seed = seed;
        study.runs.back().config.source["seed"] = seed;
      }
    }
  return study;
}

namespace {

fs::path run_dir(const Study& study, const StudyRun& run) {
  return fs::path(study.output) / run.group / ("seed-" + std::to_string(run.config.seed));
}

std::string significant(double v, const char* format = "%.4g") {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

const fs::path kWallTime = "wall_time_s.txt";  // beside alpha.json: the run's wall time, not part of its result

// The evaluations a run made, from its history.csv: the last row's second column. The file must
// be whole: its header, then one row per generation from 0, each starting with two integers, the
// evaluations never decreasing. Anything else is the reason it is not, as a message.
struct HistoryCount {
  long evaluations = 0;
  std::string damage;  // empty: the file is whole
};

// A field that is a whole number and nothing else (at most 18 digits: within a long).
std::optional<long> whole_number(const std::string& field) {
  if (field.empty() || field.size() > 18 || field.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::stol(field);
}

HistoryCount history_count(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return {0, "missing"};
  std::istringstream history(read_input_file(file.string(), kMaxJsonBytes));
  std::string line;
  if (!std::getline(history, line) || line.rfind("generation,evaluations,", 0) != 0) return {0, "no header"};
  HistoryCount count;
  long rows = 0;
  for (; std::getline(history, line); ++rows) {
    std::istringstream fields(line);
    std::string generation, evaluations;
    std::getline(fields, generation, ',');
    std::getline(fields, evaluations, ',');  // stays empty where the row has one field
    const std::optional<long> g = whole_number(generation), e = whole_number(evaluations);
    const std::string row = "row " + std::to_string(rows + 2);
    if (!g || !e) return {0, row + " is not a history row: '" + line.substr(0, 40) + "'"};
    if (*g != rows) return {0, row + " is generation " + generation + ", expected " + std::to_string(rows)};
    if (*e < count.evaluations) return {0, row + ": the evaluations decrease"};
    count.evaluations = *e;
  }
  if (rows == 0) return {0, "no generation row"};
  return count;
}

// With --resume, a run whose alpha.json and whole history.csv are there is finished (alpha.json
// is written last, with its history). One of another config is refused rather than mixed into
// the study; one whose history is damaged is made again, and says so.
bool finished(const StudyRun& run) {
  const fs::path dir = run.config.output, alpha = dir / "alpha.json";
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(alpha, ec))) return false;
  const Json recorded = read_json_file(alpha.string());
  if (!recorded.is_object() || recorded.value("config", Json()) != result_config(run.config))
    throw InputError(alpha.string() + ": a run of another config (remove it, or study into another --out)");
  if (const HistoryCount h = history_count(dir / "history.csv"); !h.damage.empty()) {
    std::cerr << "study: " << (dir / "history.csv").string() << ": " << h.damage << "; making the run again\n";
    return false;
  }
  return true;
}

// What runs.csv says of one run, read back from its files whether it ran now or before.
struct RunRecord {
  long evaluations = 0;
  Evaluation train;
  std::optional<Evaluation> heldout;
  std::string wall_time;  // seconds, a number as its file spells it; empty if unknown
};

// alpha.json's fitness value and counts (`counts`, the value under `value_key`) and its metrics.
Evaluation evaluation_of(const Json& counts, const char* value_key, const Json& metrics, const std::string& where,
                         const std::string& metrics_where) {
  auto integer = [&](const char* key) {
    return static_cast<int>(integer_within(required(counts, key, where), key_path(where, key), 0, kMaxEpisodes));
  };
  Evaluation e;
  e.fitness = finite_number(required(counts, value_key, where), key_path(where, value_key));
  e.reached = integer("reached");
  e.episodes = integer("episodes");
  read_collisions(counts, where, e);
  e.mean = metrics_from_json(metrics, metrics_where);
  return e;
}

// The seconds in wall_time_s.txt as it spells them; empty, with a warning, where the file is not
// one number.
std::string wall_time_of(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return {};
  std::string text = read_input_file(file.string(), 64);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  char* end = nullptr;
  const double seconds = std::strtod(text.c_str(), &end);
  if (!text.empty() && end == text.c_str() + text.size() && std::isfinite(seconds) && seconds >= 0) return text;
  std::cerr << "study: " << file.string() << ": '" << text.substr(0, 40) << "' is not a number of seconds; its wall time is left empty\n";
  return {};
}

RunRecord read_record(const StudyRun& run) {
  const fs::path dir = run.config.output;
  const std::string alpha_path = (dir / "alpha.json").string();
  const Json alpha = read_json_file(alpha_path);
  RunRecord r;
  r.train = evaluation_of(required(alpha, "fitness", alpha_path), "value", required(alpha, "metrics", alpha_path),
                          key_path(alpha_path, "fitness"), key_path(alpha_path, "metrics"));
  if (alpha.contains("heldout")) {
    const std::string where = key_path(alpha_path, "heldout");
    const Json& h = alpha["heldout"];
    r.heldout = evaluation_of(h, "fitness", required(h, "metrics", where), where, key_path(where, "metrics"));
  }
  const HistoryCount history = history_count(dir / "history.csv");
  if (!history.damage.empty()) throw InputError((dir / "history.csv").string() + ": " + history.damage);
  r.evaluations = history.evaluations;
  r.wall_time = wall_time_of(dir / kWallTime);
  return r;
}

// The metrics a study summarises, train then held-out, as (column, value of a record).
struct Metric {
  std::string name;
  std::function<double(const RunRecord&)> value;
};

std::vector<Metric> study_metrics(const Study& study, bool heldout) {
  using Member = double MotionMetrics::*;
  const std::vector<std::pair<std::string, Member>> motion = {
      {"time_s", &MotionMetrics::time},
      {"distance_m", &MotionMetrics::distance},
      {"energy_J", &MotionMetrics::energy},
      {"smoothness", &MotionMetrics::smoothness},
      {"max_path_deviation_m", &MotionMetrics::max_path_deviation},
      {"mean_path_deviation_m", &MotionMetrics::mean_path_deviation},
      {"chatter", &MotionMetrics::chatter},
      {"chatter_worst_joint", &MotionMetrics::chatter_worst_joint},
      {"speed_error_mps", &MotionMetrics::speed_error}};
  // The fitness value compares groups only when they share a fitness kind.
  const bool one_kind = std::all_of(study.runs.begin(), study.runs.end(), [&](const StudyRun& r) { return r.fitness == study.runs.front().fitness; });
  std::vector<Metric> metrics;
  for (const bool judged : {false, true}) {
    if (judged && !heldout) break;
    const std::string prefix = judged ? "heldout_" : "train_";
    auto of = [judged](const RunRecord& r) -> const Evaluation& { return judged ? *r.heldout : r.train; };
    metrics.push_back({prefix + "reached", [of](const RunRecord& r) { return static_cast<double>(of(r).reached); }});
    metrics.push_back({prefix + "collided", [of](const RunRecord& r) { return static_cast<double>(of(r).collided); }});
    if (one_kind) metrics.push_back({prefix + "fitness", [of](const RunRecord& r) { return of(r).fitness; }});
    for (const auto& [name, member] : motion)
      metrics.push_back({prefix + name, [of, field = member](const RunRecord& r) { return of(r).mean.*field; }});
  }
  return metrics;
}

std::string runs_csv(const Study& study, const std::vector<RunRecord>& records, const std::vector<Metric>& metrics) {
  std::ostringstream s;
  s.precision(17);
  s << "group,fitness,optimizer,seed,evaluations,train_episodes";
  if (records.front().heldout) s << ",heldout_episodes";
  for (const Metric& m : metrics) s << ',' << m.name;
  s << ",wall_time_s\n";
  for (std::size_t k = 0; k < records.size(); ++k) {
    const StudyRun& run = study.runs[k];
    const RunRecord& r = records[k];
    s << run.group << ',' << fitness_name(run.fitness) << ',' << run.optimizer << ',' << run.config.seed << ','
      << r.evaluations << ',' << r.train.episodes;
    if (r.heldout) s << ',' << r.heldout->episodes;
    for (const Metric& m : metrics) s << ',' << m.value(r);
    s << ',' << r.wall_time << '\n';
  }
  return s.str();
}

// Per group and metric, the values of its runs in seed order.
using Samples = std::vector<std::vector<std::vector<double>>>;  // [group][metric][run]

Samples samples_of(const Study& study, const std::vector<RunRecord>& records, const std::vector<Metric>& metrics) {
  Samples samples(study.groups.size(), std::vector<std::vector<double>>(metrics.size()));
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto g = static_cast<std::size_t>(std::find(study.groups.begin(), study.groups.end(), study.runs[k].group) - study.groups.begin());
    for (std::size_t m = 0; m < metrics.size(); ++m) samples[g][m].push_back(metrics[m].value(records[k]));
  }
  return samples;
}

std::string summary_csv(const Study& study, const Samples& samples, const std::vector<Metric>& metrics) {
  std::ostringstream s;
  s.precision(17);
  s << "group,metric,runs,median,q1,q3\n";
  for (std::size_t g = 0; g < study.groups.size(); ++g)
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      const Quartiles q = quartiles(samples[g][m]);
      s << study.groups[g] << ',' << metrics[m].name << ',' << samples[g][m].size() << ',' << q.median << ',' << q.q1 << ','
        << q.q3 << '\n';
    }
  return s.str();
}

// The U test of every metric between every two groups, in the groups' order.
struct GroupTest {
  std::size_t metric, a, b;
  MannWhitney test;
};

std::vector<GroupTest> group_tests(const Study& study, const Samples& samples, std::size_t metrics) {
  std::vector<GroupTest> tests;
  for (std::size_t m = 0; m < metrics; ++m)
    for (std::size_t a = 0; a < study.groups.size(); ++a)
      for (std::size_t b = a + 1; b < study.groups.size(); ++b) tests.push_back({m, a, b, mann_whitney(samples[a][m], samples[b][m])});
  return tests;
}

std::string mann_whitney_csv(const Study& study, const Samples& samples, const std::vector<Metric>& metrics,
                             const std::vector<GroupTest>& tests) {
  std::ostringstream s;
  s.precision(17);
  s << "metric,group_a,group_b,runs_a,runs_b,u_a,p,method\n";
  for (const GroupTest& t : tests)
    s << metrics[t.metric].name << ',' << study.groups[t.a] << ',' << study.groups[t.b] << ',' << samples[t.a][t.metric].size()
      << ',' << samples[t.b][t.metric].size() << ',' << t.test.u << ',' << t.test.p << ',' << (t.test.exact ? "exact" : "normal")
      << '\n';
  return s.str();
}

// A markdown table's header: `first`, then a column per entry of `columns`.
void print_header(const std::string& first, const std::vector<std::string>& columns) {
  std::cout << "| " << first << " |";
  for (const std::string& c : columns) std::cout << ' ' << c << " |";
  std::cout << "\n|---|";
  for (std::size_t k = 0; k < columns.size(); ++k) std::cout << "---|";
  std::cout << '\n';
}

// Markdown tables, a row per metric: the groups' medians with their quartiles, then the tests'
// p-values. A metric that is 0 in every run is left out (the CSV files keep it).
void print_tables(const Study& study, const Samples& samples, const std::vector<Metric>& metrics,
                  const std::vector<GroupTest>& tests) {
  auto shown_metric = [&](std::size_t m) {
    return std::any_of(samples.begin(), samples.end(), [m](const auto& group) {
      return std::any_of(group[m].begin(), group[m].end(), [](double v) { return v != 0; });
    });
  };
  print_header("metric: median (q1–q3)", study.groups);
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    if (!shown_metric(m)) continue;
    std::cout << "| " << metrics[m].name << " |";
    for (std::size_t g = 0; g < study.groups.size(); ++g) {
      const Quartiles q = quartiles(samples[g][m]);
      std::cout << ' ' << significant(q.median) << " (" << significant(q.q1) << "–" << significant(q.q3) << ") |";
    }
    std::cout << '\n';
  }
  if (tests.empty()) return;
  std::vector<std::string> pairs;
  for (const GroupTest& t : tests)
    if (t.metric == 0) pairs.push_back(study.groups[t.a] + " vs " + study.groups[t.b]);
  std::cout << '\n';
  print_header("Mann–Whitney U, two-sided p", pairs);
  for (std::size_t k = 0; k < tests.size(); k += pairs.size()) {
    if (!shown_metric(tests[k].metric)) continue;
    std::cout << "| " << metrics[tests[k].metric].name << " |";
    for (std::size_t j = k; j < k + pairs.size(); ++j)
      std::cout << ' ' << significant(tests[j].test.p, "%.2g") << (tests[j].test.exact ? "" : " (normal)") << " |";
    std::cout << '\n';
  }
}

std::string run_detail(const StudyRun& run, std::size_t done, std::size_t total, const GenerationRecord& r) {
  std::ostringstream s;
  s.precision(5);
  s << done << "/" << total << " runs done | " << run.group << " seed " << run.config.seed << ": gen " << r.generation
    << " best " << r.best;
  return s.str();
}

// Every file the study writes: its tables, and each run to make's files and wall time.
std::vector<std::string> output_files(const Study& study, const std::vector<const StudyRun*>& pending) {
  std::vector<std::string> files;
  for (const char* name : {"runs.csv", "summary.csv", "mann_whitney.csv"}) files.push_back((fs::path(study.output) / name).string());
  for (const StudyRun* run : pending) {
    const std::vector<std::string> own = evolution_output_files(run->config);
    files.insert(files.end(), own.begin(), own.end());
    files.push_back((fs::path(run->config.output) / kWallTime).string());
  }
  return files;
}

// The evaluations the runs to make will cost. One run of each group is built here (its episodes,
// its judge) before anything is written, so that a config its robot cannot run is refused before
// the first run; the others differ from it only by their seed, and are built one at a time.
long planned_evaluations(const Robot& robot, const std::vector<const StudyRun*>& pending) {
  std::map<std::string, long> per_run;  // by group
  long total = 0;
  for (const StudyRun* run : pending) {
    auto it = per_run.find(run->group);
    if (it == per_run.end()) it = per_run.emplace(run->group, Evolution(robot, run->config).budget()).first;
    total += it->second;
  }
  return total;
}

void run(StudyCommand cmd) {
  Study study = read_study(cmd.config_file);
  if (!cmd.out.empty()) study.output = cmd.out;
  if (cmd.threads) study.threads = cmd.threads;
  for (StudyRun& r : study.runs) {
    r.config.output = run_dir(study, r).string();
    if (study.threads) r.config.threads = *study.threads;
  }
  const RunConfig& first = study.runs.front().config;
  const Robot robot = load_robot(first);
  std::vector<const StudyRun*> pending;
  for (const StudyRun& r : study.runs)
    if (!(cmd.resume && finished(r))) pending.push_back(&r);
  const long budget = planned_evaluations(robot, pending);
  check_outputs(output_files(study, pending), study.inputs);
  std::error_code ec;
  fs::create_directories(study.output, ec);
  if (ec) throw InputError(study.output + ": cannot create the output directory");

  const std::size_t skipped = study.runs.size() - pending.size();
  if (skipped > 0) std::cerr << "study: " << skipped << " of " << study.runs.size() << " runs finished before, skipped\n";
  std::cerr << "study: " << pending.size() << " runs to make, " << budget << " evaluations\n";
  ProgressBar bar(budget);
  long evaluations_before = 0;  // made in this invocation by the runs before the current one
  for (std::size_t k = 0; k < pending.size(); ++k) {
    const StudyRun& r = *pending[k];
    Evolution evolution(robot, r.config);
    const auto start = std::chrono::steady_clock::now();
    long made = 0;
    evolution.run(evolution.has_checkpoint(), 0, [&](const GenerationRecord& g, long at_start) {
      made = g.evaluations - at_start;
      bar.update(evaluations_before + made, run_detail(r, skipped + k, study.runs.size(), g));
    });
    evaluations_before += made;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_file_atomically((fs::path(r.config.output) / kWallTime).string(), significant(seconds, "%.3f") + "\n");
  }
  bar.finish();

  std::vector<RunRecord> records;
  for (const StudyRun& r : study.runs) records.push_back(read_record(r));
  const std::vector<Metric> metrics = study_metrics(study, records.front().heldout.has_value());
  const Samples samples = samples_of(study, records, metrics);
  const std::vector<GroupTest> tests = group_tests(study, samples, metrics.size());
  const fs::path out = study.output;
  write_files_atomically({{(out / "runs.csv").string(), runs_csv(study, records, metrics)},
                          {(out / "summary.csv").string(), summary_csv(study, samples, metrics)},
                          {(out / "mann_whitney.csv").string(), mann_whitney_csv(study, samples, metrics, tests)}});
  std::cout << "study: " << study.runs.size() << " runs, " << study.groups.size() << " groups; wrote "
            << (out / "runs.csv").string() << ", summary.csv and mann_whitney.csv\n\n";
  print_tables(study, samples, metrics, tests);
}

}  // namespace

void add_study_command(CLI::App& app) {
  auto options = std::make_shared<StudyCommand>();
  CLI::App* cmd = app.add_subcommand("study", "Evolve a grid of runs (fitness kinds x optimisers x seeds) and compare the groups");
  cmd->add_option("--config", options->config_file, "study config (JSON); preset runs/configs/study_fitness.json")->required();
  cmd->add_option("--threads", options->threads, "evaluation threads per run (the results do not depend on it)")
      ->check(integer_from(1, kMaxThreads));
  cmd->add_option("--out", options->out, "output directory (default: the config's \"output\", else out/study)");
  cmd->add_flag("--resume", options->resume, "skip the finished runs and continue a half-finished one from its checkpoint");
  cmd->callback([options] { run(*options); });
}

}  // namespace jointly
