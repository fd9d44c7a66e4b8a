// SPDX-License-Identifier: BSD-3-Clause
#include "validation/checks.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace apflight::validation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Checks, PositiveAcceptsOnlyFiniteNumbersAboveZero) {
  EXPECT_TRUE(positive(1e-300));
  EXPECT_TRUE(positive(3.0));
  EXPECT_FALSE(positive(0.0));
  EXPECT_FALSE(positive(-0.0));
  EXPECT_FALSE(positive(-1.0));
  EXPECT_FALSE(positive(kNaN));
  EXPECT_FALSE(positive(kInf));
}

TEST(Checks, NonNegativeAcceptsZeroButNotNaNOrInfinity) {
  EXPECT_TRUE(non_negative(0.0));
  EXPECT_TRUE(non_negative(-0.0));
  EXPECT_TRUE(non_negative(2.5));
  EXPECT_FALSE(non_negative(-1e-12));
  EXPECT_FALSE(non_negative(kNaN));
  EXPECT_FALSE(non_negative(kInf));
}

TEST(Checks, NonNegativeVectorNeedsEveryCoefficient) {
  EXPECT_TRUE(non_negative(Eigen::Vector3d(0.0, 1.0, 2.0)));
  EXPECT_FALSE(non_negative(Eigen::Vector3d(0.0, -1.0, 2.0)));
  EXPECT_FALSE(non_negative(Eigen::Vector3d(0.0, 1.0, kNaN)));
  EXPECT_FALSE(non_negative(Eigen::Vector3d(kInf, 1.0, 2.0)));
  EXPECT_TRUE(non_negative(Eigen::Matrix<double, 4, 1>::Zero()));
}

}  // namespace
}  // namespace apflight::validation
