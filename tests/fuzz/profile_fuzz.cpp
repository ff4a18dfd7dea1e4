// Profiles on HRP-2's built-in URDF, through load_robot() as `jointly --profile P.json` loads
// them: the fuzzer's mutations all go to the profile, whose references (links, joints, postures)
// resolve in a real humanoid.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace jointly;
  const std::string path = fuzz::write_file("profile.json", data, size);
  Robot robot;
  if (fuzz::accepted([&] { robot = load_robot("hrp2", path); })) fuzz::check_robot(robot);
  return 0;
}
