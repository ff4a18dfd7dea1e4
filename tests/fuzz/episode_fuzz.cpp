// Episode files, through view_data() as `jointly view E.json` reads them: an accepted episode
// gives a page whose frames agree with its skeleton (3 numbers per body, a hand, a COM and a
// cycle per frame, at most kMaxPageFrames frames, cycles rising within the trace), whose series
// have a number per frame, and which writes as JSON (every number finite).
#include "fuzz_support.hpp"

#include <jointly/runs/episode_file.hpp>
#include <jointly/runs/episode_view.hpp>
#include <jointly/runs/output.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace jointly;
  const std::string path = fuzz::write_file("episode.json", data, size);
  Json view;
  if (!fuzz::accepted([&] { view = view_data(read_input_file(path, kMaxEpisodeBytes), path); })) return 0;
  const std::size_t bodies = view.at("bodies").size(), records = view.at("records").get<std::size_t>();
  const Json& frames = view.at("frames");
  const std::size_t count = frames.at("cycle").size();
  fuzz::require(count >= 1 && count <= kMaxPageFrames && count <= records, "1 to kMaxPageFrames frames, at most one per record");
  for (const char* key : {"bodies", "hand", "com"}) fuzz::require(frames.at(key).size() == count, std::string("a frame's ") + key + " per frame");
  for (std::size_t k = 0; k < count; ++k) {
    fuzz::require(frames["bodies"][k].size() == 3 * bodies, "3 numbers per body in every frame");
    fuzz::require(frames["cycle"][k].get<std::size_t>() < records, "a frame's cycle is a record of the trace");
    if (k > 0) fuzz::require(frames["cycle"][k].get<std::size_t>() > frames["cycle"][k - 1].get<std::size_t>(), "frames in the trace's order");
  }
  for (const auto& [key, values] : view.at("series").items()) fuzz::require(values.size() == count, "series " + key + " has a number per frame");
  fuzz::require(fuzz::accepted([&] { json_output_text(view, "page"); }), "the page's data writes as JSON");
  return 0;
}
