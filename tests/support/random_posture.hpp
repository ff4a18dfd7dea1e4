// Random configurations within the joint limits, for oracle comparisons.
#pragma once

#include <jointly/core/model.hpp>

#include <algorithm>
#include <numbers>
#include <random>

namespace jointly::testing {

inline Eigen::VectorXd random_posture(const Model& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.size());
  for (int i = 0; i < model.size(); ++i) {
    // Continuous joints (infinite limits) within one turn.
    const double lo = std::max(model.joints[i].lower, -std::numbers::pi);
    const double hi = std::min(model.joints[i].upper, std::numbers::pi);
    q[i] = lo < hi ? std::uniform_real_distribution<double>(lo, hi)(rng) : lo;
  }
  return q;
}

}  // namespace jointly::testing
