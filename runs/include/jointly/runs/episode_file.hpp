// The episode file: what `jointly reach --out` writes and `jointly view` reads. One JSON object:
// the episode's summary, task, robot and the like as an indented document, and under "trace" one
// record per cycle, each a line of compact JSON written straight to the file: the trace is never
// held as a JSON document, which took several times the file's size.
#pragma once

#include <jointly/core/episode.hpp>
#include <jointly/core/speed.hpp>
#include <jointly/robots/json_input.hpp>
#include <jointly/robots/robot.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace jointly {

// The largest episode file: view reads up to it, and reach refuses up front a --max-cycles whose
// file could be larger, so whatever reach writes, view reads. 256 MiB holds more than 60,000 cycles
// of HRP-2 under distributed speed control written at their widest (5 minutes at 5 ms a cycle;
// HRP-2's default 4,000 cycles take some 18 MiB at most). view holds the file's text and reads
// its records one at a time, so its memory at the limit stays about the file's size.
inline constexpr std::size_t kMaxEpisodeBytes = std::size_t{256} << 20;

// The widest number in a trace record: the shortest text that reads back as the same double
// (std::to_chars) is at most 24 characters, as in -2.2250738585072014e-308 (a sign, 17 digits, a
// point and a three-digit exponent); an integer field is an int, at most 11.
inline constexpr std::size_t kMaxNumberChars = 24;

// The bodies' world positions in a trace record: the root's, then each joint's body's.
void body_positions(const Model& model, const Eigen::VectorXd& q, Data& data, std::vector<Vec3>& bodies);

// Appends record `index` of a trace as one line of compact JSON (no newline): its q, hand, com,
// gamma, target_distance, com_distance, support_margin, waypoint, detour, hand_speed, `bodies`,
// the clearances where measured, and under speed control desired_speed with speed_gain (central)
// or speed_gains (distributed). A number that is not finite is an InputError naming `where`,
// the record and its key.
void append_cycle_text(std::string& out, const CycleRecord& r, const std::vector<Vec3>& bodies,
                       SpeedProfile::Mode speed_mode, std::size_t index, const std::string& where);

// The most characters append_cycle_text can write for a record of `model` (its joints and
// bodies, every number at its widest, every key there), with or without speed control.
std::size_t cycle_text_bound(const Model& model, bool speed_control, SpeedProfile::Mode speed_mode);

// The length of `document` as json_output_text writes it, were every number in it at its widest:
// a bound on the text of any document of its shape (the same keys and strings).
std::size_t widest_text_size(const Json& document);

// The separator before each trace record but the first: a comma, a newline and the indent.
inline constexpr std::size_t kCycleSeparatorChars = 6;

// A bound on an episode file's size: `fixed` for the head and the trace's brackets, and
// `per_cycle` for each record with its separator.
struct EpisodeSizeBound {
  std::size_t fixed = 0, per_cycle = 0;
  // For a trace of `records` (the cycles and the final state: --max-cycles + 1 at most).
  long double bytes(long long records) const { return fixed + static_cast<long double>(records) * per_cycle; }
  // The most records within `limit` bytes (0 if not even the head fits).
  long long records_within(std::size_t limit) const {
    return limit < fixed ? 0 : static_cast<long long>((limit - fixed) / per_cycle);
  }
};
// For an episode of `model` whose head (write_episode_file's) has the keys and strings of
// `head`, its numbers any.
EpisodeSizeBound episode_size_bound(const Json& head, const Model& model, bool speed_control, SpeedProfile::Mode speed_mode);

// Writes `head` (an object without "trace") with the episode's trace spliced in under "trace",
// atomically (output.hpp): an InputError naming the path if a number is not finite, and then no
// file.
void write_episode_file(const std::string& path, const Json& head, const Model& model, const Episode& e,
                        SpeedProfile::Mode speed_mode);

}  // namespace jointly
