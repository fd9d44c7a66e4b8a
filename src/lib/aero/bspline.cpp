// SPDX-License-Identifier: BSD-3-Clause
#include "aero/bspline.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace apflight::aero {

namespace {
bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}
}  // namespace

std::optional<ClampedCubicBSpline> ClampedCubicBSpline::create(std::vector<double> knots,
                                                               std::vector<double> coefs,
                                                               std::string* error) {
  auto fail = [error](std::string message) -> std::optional<ClampedCubicBSpline> {
    if (error) *error = std::move(message);
    return std::nullopt;
  };
  if (knots.size() < 2 * kOrder) {
    return fail("knot vector has " + std::to_string(knots.size()) + " entries, need at least " +
                std::to_string(2 * kOrder));
  }
  if (coefs.size() + kOrder != knots.size()) {
    return fail("has " + std::to_string(coefs.size()) + " coefficients, expected " +
                std::to_string(knots.size() - kOrder) + " (= " + std::to_string(knots.size()) +
                " knots - 4)");
  }
  if (!all_finite(knots)) return fail("knot vector contains a non-finite value");
  if (!all_finite(coefs)) return fail("coefficients contain a non-finite value");
  for (std::size_t i = 1; i < knots.size(); ++i) {
    if (knots[i] < knots[i - 1]) {
      return fail("knots decrease at index " + std::to_string(i) + " (" +
                  std::to_string(knots[i - 1]) + " -> " + std::to_string(knots[i]) + ")");
    }
  }
  const std::size_t m = knots.size();
  for (int j = 1; j < kOrder; ++j) {
    if (knots[static_cast<std::size_t>(j)] != knots[0] ||
        knots[m - 1 - static_cast<std::size_t>(j)] != knots[m - 1]) {
      return fail("knot vector is not clamped (first and last knot must each appear 4 times)");
    }
  }
  if (!(knots.front() < knots.back())) return fail("knot vector spans an empty interval");
  if (knots[kOrder] == knots[0] || knots[m - 1 - kOrder] == knots[m - 1]) {
    return fail("an end knot is repeated more than 4 times");
  }
  return ClampedCubicBSpline(std::move(knots), std::move(coefs));
}

double ClampedCubicBSpline::evaluate(double x) const {
  const double x_min = knots_.front();
  const double x_max = knots_.back();
  x = std::isfinite(x) ? std::clamp(x, x_min, x_max) : x_min;

  // Knot span i with t_i <= x < t_{i+1}, i in [3, n-1] (n coefficients); x = x_max falls into
  // the last non-empty span [t_{n-1}, t_n]. Search t_4 .. t_{n-1} for the first knot > x.
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(coefs_.size());
  const auto first = knots_.begin() + kOrder;
  const auto last = knots_.begin() + n;
  const std::ptrdiff_t i = (std::upper_bound(first, last, x) - knots_.begin()) - 1;
  const double* t = knots_.data();
  const double* c = coefs_.data();

  // Cox-de Boor recursion, degree by degree, for the kOrder basis functions that are non-zero
  // on span i: N_{i-j+r, j}, r = 0..j. left[j] = x - t_{i+1-j}, right[j] = t_{i+j} - x.
  // Every denominator is >= t_{i+1} - t_i > 0.
  double basis[kOrder] = {1.0, 0.0, 0.0, 0.0};
  double left[kOrder] = {};
  double right[kOrder] = {};
  for (int j = 1; j <= kDegree; ++j) {
    left[j] = x - t[i + 1 - j];
    right[j] = t[i + j] - x;
    double carried = 0.0;
    for (int r = 0; r < j; ++r) {
      const double ratio = basis[r] / (right[r + 1] + left[j - r]);
      basis[r] = carried + right[r + 1] * ratio;
      carried = left[j - r] * ratio;
    }
    basis[j] = carried;
  }
  return c[i - 3] * basis[0] + c[i - 2] * basis[1] + c[i - 1] * basis[2] + c[i] * basis[3];
}

}  // namespace apflight::aero
