// What a loaded scenario promises (the scenario and run config targets both check it).
#pragma once

#include "fuzz_support.hpp"

#include <jointly/fitness/scenario.hpp>

namespace jointly::fuzz {

inline void check_scenario(const Scenario& s) {
  require(!s.targets.empty(), "a scenario has targets");
  for (const Vec3& t : s.targets) require_finite(t, "target");
  require(s.episode.max_cycles >= 1, "max_cycles is at least 1");
  require_finite(s.episode.tolerance, "tolerance");
  require(s.episode.tolerance > 0, "tolerance is positive");
}

}  // namespace jointly::fuzz
