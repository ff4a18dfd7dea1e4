// Points compared in tests: within a distance, and shown both when they are not.
#pragma once

#include <jointly/core/frame.hpp>

#include <gtest/gtest.h>

namespace jointly::testing {

inline void expect_near(const Vec3& got, const Vec3& expected, double tolerance = 1e-12) {
  EXPECT_LT((got - expected).norm(), tolerance) << "(" << got.transpose() << ") is not (" << expected.transpose() << ")";
}

}  // namespace jointly::testing
