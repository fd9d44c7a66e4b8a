// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Clamped cubic B-spline s(x) = sum_i c_i N_{i,3}(x) on a non-decreasing knot vector t
// (first and last knot repeated 4 times), evaluated by the Cox-de Boor recursion.
// Set-up (create) allocates; evaluate() does not.
#include <optional>
#include <string>
#include <vector>

namespace apflight::aero {

class ClampedCubicBSpline {
 public:
  static constexpr int kDegree = 3;
  static constexpr int kOrder = kDegree + 1;

  // Requirements, each violated one reported in *error: all values finite; knots
  // non-decreasing; coefs.size() == knots.size() - 4 >= 4; first 4 and last 4 knots equal
  // (clamped) and not 5 times; knots.front() < knots.back().
  static std::optional<ClampedCubicBSpline> create(std::vector<double> knots,
                                                   std::vector<double> coefs, std::string* error);

  // s(x) with x clamped to [domain_min, domain_max]; non-finite x evaluates at domain_min.
  double evaluate(double x) const;

  double domain_min() const { return knots_.front(); }
  double domain_max() const { return knots_.back(); }
  const std::vector<double>& knots() const { return knots_; }
  const std::vector<double>& coefs() const { return coefs_; }

 private:
  ClampedCubicBSpline(std::vector<double> knots, std::vector<double> coefs)
      : knots_(std::move(knots)), coefs_(std::move(coefs)) {}
  std::vector<double> knots_;
  std::vector<double> coefs_;
};

}  // namespace apflight::aero
