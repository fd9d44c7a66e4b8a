// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A message's fixed-size array field (float position_m[3], double q[4], ...) as an Eigen column
// vector of the same scalar type, so that a module reads `msg::to_eigen(s.position_m)` instead of
// listing the coefficients by hand. Convert the scalar explicitly where it changes (.cast<>()).
#include <Eigen/Core>
#include <cstddef>

namespace apflight::msg {

template <typename T, std::size_t N>
Eigen::Matrix<T, static_cast<int>(N), 1> to_eigen(const T (&field)[N]) {
  return Eigen::Map<const Eigen::Matrix<T, static_cast<int>(N), 1>>(field);
}

}  // namespace apflight::msg
