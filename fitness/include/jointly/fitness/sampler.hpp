// The workspace sampler: targets the robot can certainly reach, drawn from random postures.
//
// A posture is drawn with every joint outside the held legs uniform within its limits, then every
// held leg closes its foot back onto where it stands (core/hold.hpp's Newton closure). The
// posture is kept when check_posture() (the oracle's forward-kinematics judge) confirms it: every
// held sole in place (1e-6 m and rad), every joint within its limits, the COM projection at least
// kSupportMargin inside the support polygon; and when its hand point lies in the workspace box.
// The hand point is the target. Failed draws are drawn again, up to kMaxDraws per target (on
// HRP-2 about 2.7 ms per target: most draws tip the COM out or put the hand outside the box).
// Uniform postures put the hand low less often: of 300 HRP-2 targets in the default box, the
// median height is 0.76 m and 18 lie below 0.4 m (seed 5).
//
// Draws are a pure function of (seed, stream, index): a generation's episodes come from the run's
// seed and the generation, the held-out episodes from a stream no generation uses.
#pragma once

#include <jointly/fitness/scenario.hpp>

#include <cstdint>
#include <vector>

namespace jointly {

inline constexpr double kSupportMargin = 0.01;  // m, as the oracle asks
inline constexpr int kMaxDraws = 100000;        // per target

struct SampledTarget {
  Vec3 target;
  Eigen::VectorXd posture;  // it came from; check_posture() accepted it
};

// `count` targets of `robot` standing at q0 in the box [low, high]; a std::runtime_error when a
// target takes more than kMaxDraws draws (a box the hand cannot reach).
std::vector<SampledTarget> sample_targets(const Robot& robot, const Eigen::VectorXd& q0, const Vec3& low, const Vec3& high,
                                          int count, std::uint64_t seed, std::uint64_t stream);

// The sampled episodes of a scenario's "sample" block for (seed, stream): its targets, each
// with a failure set of uniform size within sample.failures_min..max drawn from the pool (every
// joint outside the held legs when it names none), and the scenario's speed profile.
std::vector<EpisodeSpec> sampled_episodes(const Robot& robot, const Eigen::VectorXd& q0, const Scenario& scenario,
                                          std::uint64_t seed, std::uint64_t stream);

// Streams: generation g of a run draws stream g; the held-out episodes draw kHeldoutStream.
inline constexpr std::uint64_t kHeldoutStream = ~std::uint64_t{0};

}  // namespace jointly
