// Gains files, read over HRP-2's default gains as `jointly reach --gains G.json` reads them.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace jointly;
  const Robot& robot = fuzz::hrp2();
  const std::string path = fuzz::write_file("gains.json", data, size);
  Gains gains;
  if (!fuzz::accepted([&] { gains = read_gains(robot, path); })) return 0;
  fuzz::require(gains.alpha_target.size() == robot.model.size() && gains.alpha_com.size() == robot.model.size(),
                "one gain per joint");
  fuzz::require_finite(gains.alpha_target, "alpha_target");
  fuzz::require_finite(gains.alpha_com, "alpha_com");
  fuzz::require((gains.alpha_target.array() >= 0).all() && (gains.alpha_com.array() >= 0).all(), "gains are not negative");
  return 0;
}
