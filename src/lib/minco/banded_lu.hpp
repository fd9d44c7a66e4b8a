// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// LU factorisation without pivoting of a banded matrix, and solves with A and A^T.
// Used by MINCO, whose band matrix has a nonzero, well-scaled diagonal by construction
// (row ordering chosen so), which makes pivoting unnecessary; cost O(n p q).
#include <Eigen/Core>
#include <vector>

namespace apflight::minco {

class BandedLu {
 public:
  // n x n matrix with `lower` sub-diagonals and `upper` super-diagonals, zero-initialised.
  void resize(int n, int lower, int upper);
  void set_zero();
  int size() const { return n_; }

  // Entry access inside the band (|i - j| within the bandwidths; checked by assert only).
  double& operator()(int i, int j) { return data_[index(i, j)]; }
  double operator()(int i, int j) const { return data_[index(i, j)]; }

  // In-place factorisation A = L U. Returns false if a pivot is zero or not finite (the
  // matrix is then unusable until refilled).
  bool factorize();
  // B <- A^{-1} B, B <- A^{-T} B (B has n rows); requires factorize() == true.
  void solve(Eigen::Ref<Eigen::MatrixXd> b) const;
  void solve_transposed(Eigen::Ref<Eigen::MatrixXd> b) const;

 private:
  size_t index(int i, int j) const {
    return static_cast<size_t>(j) * static_cast<size_t>(width_) +
           static_cast<size_t>(upper_ + i - j);
  }
  int n_ = 0, lower_ = 0, upper_ = 0, width_ = 1;
  std::vector<double> data_;  // column-major band storage, width_ = lower + upper + 1
};

}  // namespace apflight::minco
