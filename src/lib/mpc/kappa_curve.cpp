// SPDX-License-Identifier: BSD-3-Clause
#include "mpc/kappa_curve.hpp"

#include <algorithm>
#include <cmath>

namespace apflight::mpc {

double kappa_at(const KappaCurve& c, double alpha_rad, double fallback) {
  if (!(c.num_points > 0 && c.num_points <= KappaCurve::kMaxPoints && c.step_rad > 0.0 &&
        std::isfinite(c.alpha_min_rad) && std::isfinite(alpha_rad)))
    return fallback;
  const double x = (alpha_rad - c.alpha_min_rad) / c.step_rad - 0.5;  // in grid points
  if (!(x >= -0.5 && x <= c.num_points - 0.5)) return fallback;       // the grid's edges
  const int i0 = static_cast<int>(std::floor(x));
  const double w1 = x - i0;
  const auto usable = [&](int i) {
    return i >= 0 && i < c.num_points && c.valid[static_cast<std::size_t>(i)] &&
           std::isfinite(c.kappa_per_m_rad[static_cast<std::size_t>(i)]);
  };
  const bool ok0 = usable(i0), ok1 = usable(i0 + 1);
  if (ok0 && ok1)
    return (1.0 - w1) * c.kappa_per_m_rad[static_cast<std::size_t>(i0)] +
           w1 * c.kappa_per_m_rad[static_cast<std::size_t>(i0 + 1)];
  if (ok0) return c.kappa_per_m_rad[static_cast<std::size_t>(i0)];
  if (ok1) return c.kappa_per_m_rad[static_cast<std::size_t>(i0 + 1)];
  return fallback;
}

void extend_to_nearest(KappaCurve* c) {
  const int n = std::clamp(c->num_points, 0, KappaCurve::kMaxPoints);
  std::array<int, KappaCurve::kMaxPoints> source{};
  int last = -1;
  for (int i = 0; i < n; ++i) {  // nearest valid point at or below i
    if (c->valid[static_cast<std::size_t>(i)]) last = i;
    source[static_cast<std::size_t>(i)] = last;
  }
  if (last < 0) return;
  int next = -1;
  for (int i = n - 1; i >= 0; --i) {  // then the nearer of that and the one above
    const std::size_t u = static_cast<std::size_t>(i);
    if (c->valid[u]) {
      next = i;
      continue;
    }
    const int below = source[u];
    const int pick = below < 0 || (next >= 0 && next - i < i - below) ? next : below;
    c->kappa_per_m_rad[u] = c->kappa_per_m_rad[static_cast<std::size_t>(pick)];
  }
  for (int i = 0; i < n; ++i) c->valid[static_cast<std::size_t>(i)] = true;
}

}  // namespace apflight::mpc
