// Reading an episode file (episode_file.hpp) for `jointly view`'s page.
#pragma once

#include <jointly/robots/json_input.hpp>

#include <cstddef>
#include <string>

namespace jointly {

// The most frames the page holds of an episode: more than the 4,001 records of a default reach,
// and some 5 MB of page for HRP-2. A longer episode is shown by this many of its cycles, evenly
// spaced, the first and the last among them (the page says so): its page stays that size and
// plays as smoothly, and view's memory stays about the file's size (the records are read one at
// a time from its text, never held as one JSON document).
inline constexpr std::size_t kMaxPageFrames = 5000;

// The episode file's text `content` as the page reads it (the definition says key by key), every
// record checked, whether the page keeps it or not. What is not an episode written by
// `jointly reach --out` is an InputError naming `file` and the key.
Json view_data(const std::string& content, const std::string& file);

}  // namespace jointly
