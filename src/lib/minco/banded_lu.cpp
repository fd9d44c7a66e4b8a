// SPDX-License-Identifier: BSD-3-Clause
#include "minco/banded_lu.hpp"

#include <algorithm>
#include <cmath>

namespace apflight::minco {

void BandedLu::resize(int n, int lower, int upper) {
  n_ = n;
  lower_ = lower;
  upper_ = upper;
  width_ = lower + upper + 1;
  data_.assign(static_cast<size_t>(n) * static_cast<size_t>(width_), 0.0);
}

void BandedLu::set_zero() {
  std::fill(data_.begin(), data_.end(), 0.0);
}

bool BandedLu::factorize() {
  for (int k = 0; k < n_; ++k) {
    const double pivot = (*this)(k, k);
    if (!(std::abs(pivot) > 0.0) || !std::isfinite(pivot)) return false;
    const int i_max = std::min(k + lower_, n_ - 1);
    const int j_max = std::min(k + upper_, n_ - 1);
    for (int i = k + 1; i <= i_max; ++i) (*this)(i, k) /= pivot;
    for (int j = k + 1; j <= j_max; ++j) {
      const double akj = (*this)(k, j);
      if (akj == 0.0) continue;
      for (int i = k + 1; i <= i_max; ++i) (*this)(i, j) -= (*this)(i, k) * akj;
    }
  }
  return true;
}

void BandedLu::solve(Eigen::Ref<Eigen::MatrixXd> b) const {
  for (int j = 0; j < n_; ++j) {  // L y = b, unit lower
    const int i_max = std::min(j + lower_, n_ - 1);
    for (int i = j + 1; i <= i_max; ++i) b.row(i) -= (*this)(i, j) * b.row(j);
  }
  for (int j = n_ - 1; j >= 0; --j) {  // U x = y
    b.row(j) /= (*this)(j, j);
    const int i_min = std::max(0, j - upper_);
    for (int i = i_min; i < j; ++i) b.row(i) -= (*this)(i, j) * b.row(j);
  }
}

void BandedLu::solve_transposed(Eigen::Ref<Eigen::MatrixXd> b) const {
  for (int j = 0; j < n_; ++j) {  // U^T y = b, lower triangular
    const int i_min = std::max(0, j - upper_);
    for (int i = i_min; i < j; ++i) b.row(j) -= (*this)(i, j) * b.row(i);
    b.row(j) /= (*this)(j, j);
  }
  for (int j = n_ - 1; j >= 0; --j) {  // L^T x = y, unit upper
    const int i_max = std::min(j + lower_, n_ - 1);
    for (int i = j + 1; i <= i_max; ++i) b.row(j) -= (*this)(i, j) * b.row(i);
  }
}

}  // namespace apflight::minco
