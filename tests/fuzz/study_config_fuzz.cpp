// Study configs, through read_study() as `jointly study --config S.json` reads them. The config
// sits beside a copy of runs/configs/, so that the presets' relative base and scenario paths
// resolve as they do in the source tree. An accepted study is a whole grid: one group per fitness
// kind and optimiser, each once, every group with the same seeds, each run's config its group's
// with its seed.
#include "scenario_check.hpp"

#include <jointly/runs/study_config.hpp>

#include <filesystem>
#include <set>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::filesystem::copy(JOINTLY_FUZZ_CONFIGS, jointly::fuzz::temp_dir(), std::filesystem::copy_options::recursive);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace jointly;
  const std::string path = fuzz::write_file("study.json", data, size);
  Study study;
  if (!fuzz::accepted([&] { study = read_study(path); })) return 0;
  fuzz::require(!study.groups.empty() && !study.runs.empty(), "a study has groups and runs");
  fuzz::require(study.runs.size() <= kMaxStudyRuns, "a study makes at most kMaxStudyRuns runs");
  fuzz::require(study.runs.size() % study.groups.size() == 0, "every group has as many runs");
  fuzz::require(std::set<std::string>(study.groups.begin(), study.groups.end()).size() == study.groups.size(), "groups are named once");
  const std::size_t per_group = study.runs.size() / study.groups.size();
  for (std::size_t k = 0; k < study.runs.size(); ++k) {
    const StudyRun& run = study.runs[k];
    fuzz::require(run.group == study.groups[k / per_group], "runs come group by group, in the groups' order");
    fuzz::require(run.config.seed == study.runs[k % per_group].config.seed, "every group has the same seeds, in order");
    fuzz::require(run.config.source.value("seed", Json()) == Json(run.config.seed), "a run's record holds its seed");
    fuzz::require(run.config.fitness == run.fitness, "a run's config has its group's fitness");
    fuzz::check_scenario(run.config.scenario);
  }
  std::set<std::uint64_t> seeds;
  for (std::size_t k = 0; k < per_group; ++k) seeds.insert(study.runs[k].config.seed);
  fuzz::require(seeds.size() == per_group, "a seed is listed once");
  if (study.threads) fuzz::require(*study.threads >= 1, "threads is at least 1");
  return 0;
}
