// Robot loading: a URDF and, optionally, a profile for it, through load_robot() as
// `jointly --robot R.urdf --profile P.json` loads them. The input is the URDF, then optionally a
// line "=== profile ===" and the profile: one input covers the URDF parser, the tree builder and
// the profile's references into the tree (soles, hand, postures, gains), so the fuzzer can break
// either side of a pair that only fails together (a profile rooted in a detached loop).
#include "fuzz_support.hpp"

#include <optional>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace jointly;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view separator = "\n=== profile ===\n";
  const std::size_t split = input.find(separator);
  const std::string urdf = fuzz::write_file("robot.urdf", data, std::min(split, size));
  std::optional<std::string> profile;
  if (split != std::string_view::npos) {
    const std::size_t start = split + separator.size();
    profile = fuzz::write_file("robot.profile.json", data + start, size - start);
  }
  Robot robot;
  if (fuzz::accepted([&] { robot = load_robot(urdf, profile); })) fuzz::check_robot(robot);
  return 0;
}
