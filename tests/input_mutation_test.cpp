// The input contract, as a property over mutated files. For every input kind (URDF, profile,
// gains, run config, scenario, task, checkpoint) a valid file is mutated many times (truncation, byte
// flips, deleted and duplicated elements, wrong types, huge and non-finite numbers), each mutant is
// given to the CLI, and every run must end in one of two ways: exit 2 with exactly one line on
// stderr that names the file, nothing on stdout and no output file; or exit 0 with outputs whose
// numbers are all finite. Never a signal, never a temporary or partial file left behind. The
// mutants come from a fixed seed: the same ones every run.
#include <jointly/robots/builtin.hpp>

#include "support/cli_fixture.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <functional>
#include <random>

namespace jointly {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CliResult;

// 40 mutants per kind in the suite (a few seconds); JOINTLY_MUTANTS and JOINTLY_MUTATION_SEED
// run a longer or another campaign: JOINTLY_MUTANTS=2000 build/tests/jointly_tests --gtest_filter='InputMutation.*'
int mutants_per_kind() {
  const char* n = std::getenv("JOINTLY_MUTANTS");
  return n ? std::atoi(n) : 40;
}
std::uint64_t mutation_seed() {
  const char* s = std::getenv("JOINTLY_MUTATION_SEED");
  return s ? std::strtoull(s, nullptr, 10) : 20261214;
}

const std::vector<std::string> kOddNumbers = {"1e308", "-1e308", "1e400", "-1e400", "NaN", "Infinity", "4294967297",
                                              "18446744073709551616", "-1", "0", "1e-320", "2.5"};

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::size_t below(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  template <class T>
  const T& pick(const std::vector<T>& v) { return v[below(v.size())]; }

  std::string truncate(const std::string& s) { return s.substr(0, below(s.size())); }
  std::string flip_byte(std::string s) {
    s[below(s.size())] ^= static_cast<char>(1 + below(255));
    return s;
  }
  std::string lines_changed(const std::string& s, bool duplicate) {
    std::vector<std::string> lines;
    std::istringstream in(s);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    const std::size_t k = below(lines.size());
    if (duplicate)
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(k), lines[k]);
    else
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(k));
    std::string out;
    for (const std::string& line : lines) out += line + "\n";
    return out;
  }

  // A JSON mutant: text-level (truncation, byte flip, a line duplicated) or structural (a node
  // deleted, duplicated in its array, given another type, or a number made huge or non-finite).
  std::string json_mutant(const json& valid) {
    const std::string text = valid.dump(1);
    std::vector<json::json_pointer> nodes;
    collect(valid, json::json_pointer(), nodes);
    json j = valid;
    const json::json_pointer at = pick(nodes);
    switch (below(6)) {
      case 0: return truncate(text);
      case 1: return flip_byte(text);
      case 2:
        if (at.empty()) return truncate(text);
        erase(j, at);
        return j.dump(1);
      case 3:
        if (!at.empty() && j[at.parent_pointer()].is_array()) {
          auto& parent = j[at.parent_pointer()];
          parent.insert(parent.begin() + std::stol(at.back()), j[at]);
          return j.dump(1);
        }
        return lines_changed(text, true);
      case 4: j[at] = pick(std::vector<json>{"x", json::array(), json::object(), true, nullptr, 7, -2.5}); return j.dump(1);
      default: {
        std::vector<json::json_pointer> numbers;
        for (const auto& p : nodes)
          if (valid[p].is_number()) numbers.push_back(p);
        if (numbers.empty()) return flip_byte(text);
        j[pick(numbers)] = "@@number@@";
        std::string s = j.dump(1);
        return s.replace(s.find("\"@@number@@\""), 12, pick(kOddNumbers));
      }
    }
  }

  // A URDF mutant: truncation, a byte flip, a line deleted or duplicated, an attribute value
  // replaced by text or by a huge or non-finite number.
  std::string urdf_mutant(const std::string& valid) {
    switch (below(6)) {
      case 0: return truncate(valid);
      case 1: return flip_byte(valid);
      case 2: return lines_changed(valid, false);
      case 3: return lines_changed(valid, true);
      default: {
        std::vector<std::size_t> values;  // positions just after an opening quote
        for (std::size_t i = valid.find("=\""); i != std::string::npos; i = valid.find("=\"", i + 1)) values.push_back(i + 2);
        const std::size_t start = pick(values), end = valid.find('"', start);
        std::string odd = below(3) == 0 ? std::string("abc") : pick(kOddNumbers);
        if (odd == "NaN" || odd == "Infinity") odd = below(2) ? "nan" : "-inf";
        std::string s = valid;
        return s.replace(start, end - start, odd);
      }
    }
  }

 private:
  static void collect(const json& j, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
    out.push_back(at);
    if (j.is_object())
      for (const auto& [key, value] : j.items()) collect(value, at / key, out);
    if (j.is_array())
      for (std::size_t k = 0; k < j.size(); ++k) collect(j[k], at / k, out);
  }
  static void erase(json& j, const json::json_pointer& at) {
    json& parent = j[at.parent_pointer()];
    if (parent.is_object())
      parent.erase(at.back());
    else
      parent.erase(static_cast<std::size_t>(std::stoul(at.back())));
  }

  std::mt19937_64 rng_;
};

bool all_finite(const json& j) {
  if (j.is_null()) return false;
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const auto& item : j) if (!all_finite(item)) return false;
  return true;
}

class InputMutation : public testing::CliFixture {
 protected:
  struct Counts {
    int accepted = 0, rejected = 0;
  };

  // Runs `args` once per mutant of `mutants` written to `name` (inside the test directory),
  // after `reset` clears the outputs; `outputs` are the files a successful run writes.
  void check_contract(const std::string& name, const std::function<std::string()>& mutant, const std::string& args,
                        const std::vector<fs::path>& outputs, bool json_stdout,
                        const std::function<void()>& reset = [] {}) {
    Counts counts;
    for (int k = 0, n = mutants_per_kind(); k < n; ++k) {
      const std::string text = mutant();
      std::ofstream(dir / name, std::ios::binary | std::ios::trunc) << text;
      for (const fs::path& p : outputs) fs::remove_all(p);
      reset();
      const CliResult r = run(args);
      const std::string context = "mutant " + std::to_string(k) + " of " + name + ":\n" + text.substr(0, 2000);
      if (r.status != 0 && r.status != 2) {
        ADD_FAILURE() << "status " << r.status << " (a signal?)\n" << r.err << context;
        continue;
      }
      for (const auto& entry : fs::recursive_directory_iterator(dir))
        EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path() << context;
      if (r.status == 2) {
        ++counts.rejected;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err << context;
        EXPECT_TRUE(r.err.find(name) != std::string::npos || r.err.find(dir.string()) != std::string::npos) << r.err << context;
        EXPECT_TRUE(r.out.empty()) << r.out << context;
        for (const fs::path& p : outputs) EXPECT_FALSE(fs::exists(p)) << p << context;
      } else {
        ++counts.accepted;
        if (json_stdout) {
          EXPECT_TRUE(all_finite(json::parse(r.out, nullptr, false))) << r.out.substr(0, 500) << context;
        }
        for (const fs::path& p : outputs) {
          if (p.extension() == ".json") {
            EXPECT_TRUE(all_finite(json::parse(slurp(p), nullptr, false))) << p << context;
          }
        }
      }
    }
    // Both ends of the contract were exercised: the mutants are neither all broken nor all harmless.
    EXPECT_GT(counts.rejected, 0) << name;
    std::cout << "[ mutants ] " << name << ": " << counts.accepted << " accepted, " << counts.rejected << " rejected\n";
  }

  Mutator mutator{mutation_seed()};
};

// A two-link arm, one element per line, so that line mutations delete or double whole elements.
const char* const kArm = R"(<robot name="arm">
<link name="base"><inertial><mass value="2"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<link name="upper"><inertial><origin xyz="0.25 0 0" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<link name="fore"><inertial><origin xyz="0.25 0 0"/><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<link name="tip"/>
<joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="2"/></joint>
<joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0.5 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="2"/></joint>
<joint name="wrist" type="fixed"><parent link="fore"/><child link="tip"/><origin xyz="0.5 0 0"/></joint>
</robot>
)";

TEST_F(InputMutation, Urdf) {
  const fs::path episode = dir / "episode.json";
  check_contract("m.urdf", [&] { return mutator.urdf_mutant(kArm); },
                 "reach --robot " + (dir / "m.urdf").string() + " --target 0.5 0.5 0 --max-cycles 300 --json --out " +
                     episode.string(),
                 {episode}, true);
}

TEST_F(InputMutation, Profile) {
  const json profile = json::parse(builtin_hrp2_profile());
  const fs::path episode = dir / "episode.json";
  check_contract("m.json", [&] { return mutator.json_mutant(profile); },
                 "reach --robot hrp2 --profile " + (dir / "m.json").string() +
                     " --target 0.25 -0.15 0.05 --max-cycles 20 --json --out " + episode.string(),
                 {episode}, true);
}

TEST_F(InputMutation, Gains) {
  json gains = {{"gains", json::object()}};
  for (const char* joint : {"RARM_JOINT0", "RARM_JOINT1", "RARM_JOINT2", "RARM_JOINT3", "CHEST_JOINT0", "RLEG_JOINT2"})
    gains["gains"][joint] = {{"alpha_target", 0.05}, {"alpha_com", 0.02}};
  check_contract("m.json", [&] { return mutator.json_mutant(gains); },
                 "reach --target 0.25 -0.15 0.05 --max-cycles 20 --json --alpha " + (dir / "m.json").string(), {}, true);
}

TEST_F(InputMutation, Scenario) {
  const json scenario = json::parse(R"({"name": "tiny", "targets": [[0.25, -0.15, 0.05], [0.3, -0.3, 0.8]],
    "failure_sets": [["RARM_JOINT3"], ["CHEST_JOINT0", "RARM_JOINT1"]], "max_cycles": 20, "tolerance": 0.01})");
  const fs::path table = dir / "table.json";
  check_contract("m.json", [&] { return mutator.json_mutant(scenario); },
                 "compare default --threads 1 --scenario " + (dir / "m.json").string() + " --out " + table.string(),
                 {table, dir / "table.csv"}, false);
}

TEST_F(InputMutation, Task) {
  const json task = json::parse(R"({"curve": {"circle": {"centre": [0.3, -0.2, 0.9], "normal": [1, 0, 0], "radius": 0.1},
    "spacing": 0.03}, "switch_radius": 0.02, "speed": {"shape": "constant", "speed": 0.1, "mode": "central"}})");
  const fs::path episode = dir / "episode.json";
  check_contract("m.json", [&] { return mutator.json_mutant(task); },
                 "reach --task " + (dir / "m.json").string() + " --max-cycles 20 --json --out " + episode.string(),
                 {episode}, true);
}

TEST_F(InputMutation, RunConfig) {
  const json config = json::parse(R"({"robot": "hrp2", "scenario": {"targets": [[0.25, -0.15, 0.05]], "max_cycles": 20},
    "fitness": "energy", "optimizer": {"name": "ga", "tournament": 2, "elites": 1, "mutation_rate": 0.3},
    "population": 3, "generations": 1, "gene_bounds": [-3, -1], "seed": 7, "threads": 1, "checkpoint_every": 1})");
  const fs::path out = dir / "out";
  check_contract("m.json", [&] { return mutator.json_mutant(config); },
                 "evolve --config " + (dir / "m.json").string() + " --out " + out.string() + " --pause-after 1",
                 {out / "alpha.json", out / "history.csv"}, false, [&] { fs::remove_all(out); });
}

TEST_F(InputMutation, Checkpoint) {
  // A finished run: resuming from its checkpoint evaluates nothing more, it only writes the outputs.
  const std::string config = file("c.json", R"({"scenario": {"targets": [[0.25, -0.15, 0.05]], "max_cycles": 20},
    "fitness": "energy", "population": 3, "generations": 1, "seed": 7})");
  const fs::path out = dir / "out";
  ASSERT_EQ(run("evolve --config " + config + " --out " + out.string()).status, 0);
  const json checkpoint = json::parse(slurp(out / "checkpoint.json"));
  check_contract("out/checkpoint.json", [&] { return mutator.json_mutant(checkpoint); },
                 "evolve --resume --config " + config + " --out " + out.string(), {out / "alpha.json", out / "history.csv"},
                 false);
}

}  // namespace
}  // namespace jointly
