// Scenario files, through load_scenario() as `jointly compare --scenario S.json` loads them, then
// resolved on HRP-2 (failure sets name its joints) and written back as a run's record holds them:
// the record must read back to the same scenario.
#include "scenario_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace jointly;
  const std::string path = fuzz::write_file("scenario.json", data, size);
  Scenario s;
  if (!fuzz::accepted([&] { s = load_scenario(path); })) return 0;
  fuzz::check_scenario(s);
  fuzz::require_read_as_written(read_json_file(path), "max_cycles", s.episode.max_cycles, "max_cycles");
  fuzz::accepted([&] { scenario_episodes(fuzz::hrp2(), s); });
  Scenario again;
  fuzz::require(fuzz::accepted([&] { again = read_scenario(scenario_json(s), "record"); }), "the record reads back");
  fuzz::require(scenario_json(again) == scenario_json(s), "the record reads back to the same scenario");
  return 0;
}
