// Study configs, for `jointly study` (runs/src/study_command.cpp): a grid of evolution runs,
// fitness kinds x optimisers x seeds, on one base run config.
//
// The config (JSON; validated like a run config, an error names the file and key):
// {
//   "base": "energy.json" | {run config},   the runs' config (run_config.hpp), relative to this file
//   "fitness": ["time", "distance", "energy"],           at least one, each once
//   "optimizers": [{"name": "ga", "label": "ga"}, ...],  optional, default the base's; a run
//                  config's "optimizer" object, plus a "label" naming its groups (default "ga",
//                  "nlopt-ALGORITHM" or "pagmo-ALGORITHM", with "-POLISH" when it polishes)
//   "seeds": [1, 2, 3],                                  at least one, each once
//   "scenario": "scenarios/hrp2_train.json",             optional: every run's scenario in
//                                                        place of the base's
//   "heldout": "scenarios/hrp2_heldout.json",            optional: judges every champion (the
//                                                        scenario's own "heldout" otherwise)
//   "output": "out/study", "threads": 2                  optional; --out and --threads override
// }
// A group is a fitness kind with an optimiser, named "FITNESS-LABEL". A study makes at most
// kMaxStudyRuns runs.
#pragma once

#include <jointly/runs/run_config.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace jointly {

constexpr std::size_t kMaxStudyRuns = 10000;

// One run of the grid.
struct StudyRun {
  std::string group, optimizer;  // optimizer: the label
  FitnessKind fitness = FitnessKind::energy;
  RunConfig config;  // its output is DIR/group/seed-S
};

struct Study {
  std::vector<std::string> groups;  // in the grid's order: fitness kinds, then optimisers
  std::vector<StudyRun> runs;       // group by group, seeds in the config's order
  std::string output = "out/study";
  std::optional<int> threads;
  std::vector<std::string> inputs;  // the study config and the files its runs read
};

// The study config at `path`, every run's config parsed and checked: an InputError names the
// file and key of the first problem.
Study read_study(const std::string& path);

}  // namespace jointly
