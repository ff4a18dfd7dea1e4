// Random configurations within the joint limits, for oracle comparisons.
#pragma once

#include <jointly/core/model.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace jointly::testing {

inline Eigen::VectorXd random_posture(const Model& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.size());
  for (int i = 0; i < model.size(); ++i) {
    const double lo = std::max(model.joints[i].lower, -M_PI), hi = std::min(model.joints[i].upper, M_PI);
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

}  // namespace jointly::testing
