// Paths of thousands of waypoints: following one and judging the hand's deviation from it take
// the same results as measuring every segment, with the work of a few segments a cycle. The
// oracles are brute-force scans written here: the path follower as it was before its segments
// were boxed, and the deviation as the distance to every segment, in long double.
#include <jointly/core/episode.hpp>
#include <jointly/core/segment_boxes.hpp>
#include <jointly/core/task.hpp>
#include <jointly/fitness/metrics.hpp>

#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace jointly {
namespace {

using testing::hrp2;

// A wavy loop of `n` waypoints about the chest, 3D so that the boxes are not flat.
std::vector<Vec3> wavy_loop(int n) {
  std::vector<Vec3> w;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / (n - 1);
    w.emplace_back(0.3 + 0.02 * std::sin(7 * t), -0.2 + 0.1 * std::cos(t), 0.9 + 0.1 * std::sin(t));
  }
  return w;
}

// The distance from p to the segment [a, b], in long double: the oracle's own formula.
long double oracle_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  long double ab[3], ap[3], dot = 0, length2 = 0;
  for (int k = 0; k < 3; ++k) {
    ab[k] = static_cast<long double>(b[k]) - a[k];
    ap[k] = static_cast<long double>(p[k]) - a[k];
    dot += ab[k] * ap[k];
    length2 += ab[k] * ab[k];
  }
  const long double t = length2 > 0 ? std::clamp(dot / length2, 0.0L, 1.0L) : 0.0L;
  long double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += (ap[k] - t * ab[k]) * (ap[k] - t * ab[k]);
  return std::sqrt(d2);
}

// Hands near the path (within `off` of a point on it), walking along it, then points anywhere in
// a metre cube about it, the waypoints themselves and the loop's centre.
std::vector<Vec3> hands_about(const std::vector<Vec3>& w, double off, bool anywhere) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<Vec3> hands = {w.front() + Vec3(0.05, 0, 0)};  // the start: off the path
  for (std::size_t k = 0; k < w.size(); k += 3) hands.push_back(w[k] + off * Vec3(unit(random), unit(random), unit(random)));
  if (!anywhere) return hands;
  for (int k = 0; k < 300; ++k) hands.emplace_back(0.3 + 0.5 * unit(random), -0.2 + 0.5 * unit(random), 0.9 + 0.5 * unit(random));
  for (std::size_t k = 0; k < w.size(); k += 97) hands.push_back(w[k]);
  hands.emplace_back(0.3, -0.2, 0.9);
  return hands;
}

TEST(LongPath, TheDeviationIsTheNearestOfAllSegmentsBitForBit) {
  const std::vector<Vec3> w = wavy_loop(10000);
  const std::vector<Vec3> hands = hands_about(w, 0.01, true);
  PathDeviation deviation(w);
  double brute_max = 0, brute_sum = 0;  // every segment, with the library's own segment_distance
  long double oracle_max = 0, oracle_sum = 0;
  for (const Vec3& hand : hands) {
    deviation.observe(hand);
    double nearest = segment_distance(hand, hands.front(), w.front());
    long double oracle = oracle_segment_distance(hand, hands.front(), w.front());
    for (std::size_t k = 1; k < w.size(); ++k) {
      nearest = std::min(nearest, segment_distance(hand, w[k - 1], w[k]));
      oracle = std::min(oracle, oracle_segment_distance(hand, w[k - 1], w[k]));
    }
    brute_max = std::max(brute_max, nearest);
    brute_sum += nearest;
    oracle_max = std::max(oracle_max, oracle);
    oracle_sum += oracle;
  }
  EXPECT_EQ(deviation.max(), brute_max);
  EXPECT_EQ(deviation.mean(), brute_sum / static_cast<double>(hands.size()));
  EXPECT_NEAR(deviation.max(), static_cast<double>(oracle_max), 1e-12);
  EXPECT_NEAR(deviation.mean(), static_cast<double>(oracle_sum / hands.size()), 1e-12);
  EXPECT_GT(deviation.max(), 0.3);  // the cube's corners are far from the path: the case is not all near
}

TEST(LongPath, TheDeviationOfAHandNearThePathMeasuresAFewSegments) {
  // Measuring every segment is 10,000 an observation; near the path, the boxes that may hold a
  // nearer point are those of the few segments about the nearest one.
  const std::vector<Vec3> w = wavy_loop(10000);
  const std::vector<Vec3> hands = hands_about(w, 0.005, false);
  PathDeviation deviation(w);
  for (const Vec3& hand : hands) deviation.observe(hand);
  const double per_observation = static_cast<double>(deviation.segments_measured()) / static_cast<double>(hands.size());
  EXPECT_LT(per_observation, 100) << "of " << w.size() - 1 << " segments";
  EXPECT_GE(per_observation, 1);  // it measures something: the start's segment at least
}

TEST(LongPath, SegmentBoxesFindEverySegmentAtTheNearestDistanceAndOnlyWithinTheRange) {
  // Ties: a line walked back and forth, every segment [0, 1] along x, and a point 1 m above its
  // middle, exactly 1 m from each: every segment of the range must be measured.
  std::vector<Vec3> line;
  for (int k = 0; k < 1000; ++k) line.emplace_back(k % 2, 0, 0);
  const SegmentBoxes line_boxes(line);
  for (const auto& [first, last] : {std::pair{1, 999}, std::pair{10, 20}, std::pair{999, 999}}) {
    std::vector<int> measured;
    const double nearest = line_boxes.search(Vec3(0.5, 1, 0), first, last, std::numeric_limits<double>::infinity(), [&](int k) {
      measured.push_back(k);
      return segment_distance(Vec3(0.5, 1, 0), line[static_cast<std::size_t>(k) - 1], line[static_cast<std::size_t>(k)]);
    });
    EXPECT_EQ(nearest, 1.0);
    std::sort(measured.begin(), measured.end());
    ASSERT_EQ(measured.size(), static_cast<std::size_t>(last - first + 1)) << first << ".." << last;
    for (int k = first; k <= last; ++k) EXPECT_EQ(measured[static_cast<std::size_t>(k - first)], k);
  }
  // A range of the wavy loop: the nearest of its segments, not of the whole loop's.
  const std::vector<Vec3> w = wavy_loop(2000);
  const SegmentBoxes boxes(w);
  std::mt19937 random(3);
  std::uniform_int_distribution<int> index(1, 1999);
  for (const Vec3& p : hands_about(w, 0.02, true)) {
    const int a = index(random), b = index(random), first = std::min(a, b), last = std::max(a, b);
    bool outside = false;
    const double nearest = boxes.search(p, first, last, std::numeric_limits<double>::infinity(), [&](int k) {
      outside |= k < first || k > last;
      return segment_distance(p, w[static_cast<std::size_t>(k) - 1], w[static_cast<std::size_t>(k)]);
    });
    double brute = std::numeric_limits<double>::infinity();
    for (int k = first; k <= last; ++k)
      brute = std::min(brute, segment_distance(p, w[static_cast<std::size_t>(k) - 1], w[static_cast<std::size_t>(k)]));
    ASSERT_EQ(nearest, brute) << first << ".." << last;
    ASSERT_FALSE(outside) << first << ".." << last;
  }
}

// The path follower as run_episode had it before its segments were boxed: every segment from the
// hand's last one to the active waypoint's, and the attractor's segment walked to.
struct ScanningFollower {
  std::vector<double> at;
  std::size_t segment = 1;
  long long measured = 0;

  explicit ScanningFollower(const std::vector<Vec3>& w) : at(w.size(), 0.0) {
    std::vector<double> beyond(w.size(), 0.0);
    for (std::size_t k = w.size() - 1; k-- > 0;) beyond[k] = beyond[k + 1] + (w[k + 1] - w[k]).norm();
    for (std::size_t k = 0; k < w.size(); ++k) at[k] = beyond[0] - beyond[k];
  }
  double position(const std::vector<Vec3>& w, const Vec3& hand, std::size_t active) {
    double nearest = std::numeric_limits<double>::infinity(), arc = 0;
    const std::size_t from = segment;
    for (std::size_t k = from; k <= std::max(from, active); ++k) {
      ++measured;
      const Vec3 piece = w[k] - w[k - 1];
      const double length = at[k] - at[k - 1];
      const double along = length > 0 ? std::clamp((hand - w[k - 1]).dot(piece) / length, 0.0, length) : 0.0;
      const double distance = (hand - w[k - 1] - (length > 0 ? along / length : 0.0) * piece).squaredNorm();
      if (distance < nearest) {
        nearest = distance;
        arc = at[k - 1] + along;
        segment = k;
      }
    }
    return arc;
  }
  Vec3 point(const std::vector<Vec3>& w, double arc, std::size_t from) const {
    std::size_t k = from;
    while (k + 1 < w.size() && arc > at[k]) ++k;
    const double length = at[k] - at[k - 1];
    if (arc >= at[k] || length <= 0) return w[k];
    return w[k - 1] + (std::max(0.0, arc - at[k - 1]) / length) * (w[k] - w[k - 1]);
  }
  Vec3 attractor(const Task& task, std::size_t active, const Vec3& hand, double lead) {
    const std::vector<Vec3>& w = task.waypoints;
    if (active == 0 || lead <= 0) return w[active];
    return point(w, std::min(position(w, hand, active), at[active]) + lead, std::min(segment, active));
  }
};

TEST(LongPath, TenThousandWaypointsAreFollowedAsByScanningAtAFewSegmentsACycle) {
  // The chest circle sampled every 0.063 mm: 10,000 waypoints, some 300 of them within the
  // switching radius of the hand, which a scan from the hand's segment to the active waypoint's
  // measures every cycle.
  Task task;
  task.waypoints = sample_circle({0.3, -0.2, 0.9}, {1, 0, 0}, 0.1, 2 * std::numbers::pi * 0.1 / 9999 * (1 + 1e-6));
  ASSERT_EQ(task.waypoints.size(), 10000u);
  std::vector<Vec3> attractors;
  MetricsRecorder recorder(hrp2().robot.model, 0.005, task);
  std::vector<Vec3> hands, followed;  // the shared hand (the metrics'), the hand point the episode followed
  const BodyPoint hand_point = stance_controller(hrp2().robot, hrp2().q0, hrp2().robot.default_gains).hand;
  const Episode e = hrp2().reach(task, {}, [&](const CycleState& s) {
    attractors.push_back(s.agents.shared.target);
    hands.push_back(s.agents.shared.hand);
    followed.push_back(world_point(hrp2().robot.model, s.kinematics, hand_point));
    recorder.observe(s);
  });
  ASSERT_EQ(e.outcome, Outcome::reached) << outcome_name(e.outcome);
  ASSERT_EQ(e.detours, 0);  // every attractor is the path's
  ScanningFollower scan(task.waypoints);
  const double lead = task.lead * task.switch_radius;
  for (std::size_t c = 0; c < e.trace.size(); ++c)
    ASSERT_EQ(attractors[c], scan.attractor(task, static_cast<std::size_t>(e.trace[c].waypoint), followed[c], lead))
        << "cycle " << c;
  const double per_cycle = static_cast<double>(e.path_segments_measured) / e.cycles;
  const double scanned_per_cycle = static_cast<double>(scan.measured) / e.cycles;
  EXPECT_GT(scanned_per_cycle, 100);  // the case is one where scanning costs
  EXPECT_LT(per_cycle, 50) << "the scan measured " << scanned_per_cycle << " a cycle";
  // The deviation the recorder took, against every segment measured for every hand.
  double brute_max = 0, brute_sum = 0;
  for (const Vec3& hand : hands) {
    double nearest = segment_distance(hand, hands.front(), task.waypoints.front());
    for (std::size_t k = 1; k < task.waypoints.size(); ++k)
      nearest = std::min(nearest, segment_distance(hand, task.waypoints[k - 1], task.waypoints[k]));
    brute_max = std::max(brute_max, nearest);
    brute_sum += nearest;
  }
  EXPECT_EQ(recorder.metrics().max_path_deviation, brute_max);
  EXPECT_EQ(recorder.metrics().mean_path_deviation, brute_sum / static_cast<double>(hands.size()));
}

}  // namespace
}  // namespace jointly
