// SPDX-License-Identifier: BSD-3-Clause
#include "aero_estimator/cz_slope_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "validation/checks.hpp"

namespace apflight::aero_estimator {

namespace {
using validation::positive;
}  // namespace

bool valid(const CzSlopeEstimatorParams& p) {
  if (!(positive(p.sample_rate_hz) && positive(p.cutoff_hz) &&
        p.cutoff_hz < 0.5 * p.sample_rate_hz && std::isfinite(p.min_speed_mps) &&
        p.min_speed_mps >= 0.0 && std::isfinite(p.alpha_min_rad) &&
        std::isfinite(p.alpha_max_rad) && p.alpha_min_rad < p.alpha_max_rad &&
        positive(p.bin_width_rad) && positive(p.bin_memory_samples) &&
        p.bin_memory_samples >= 1.0 && positive(p.min_bin_samples) &&
        p.min_bin_samples <= p.bin_memory_samples && positive(p.half_width_rad) && p.min_bins >= 2))
    return false;
  const double bins = std::ceil((p.alpha_max_rad - p.alpha_min_rad) / p.bin_width_rad);
  return bins <= CzSlopeEstimator::kMaxBins && p.min_bins <= bins;
}

CzSlopeEstimator::CzSlopeEstimator(const CzSlopeEstimatorParams& params)
    : params_(params), params_ok_(valid(params)) {
  if (params_ok_) {
    alpha_lpf_.configure(params_.sample_rate_hz, params_.cutoff_hz);
    num_bins_ = static_cast<int>(
        std::ceil((params_.alpha_max_rad - params_.alpha_min_rad) / params_.bin_width_rad));
  }
  reset();
}

void CzSlopeEstimator::reset() {
  filter_started_ = false;
  bins_.fill(Bin{});
}

int CzSlopeEstimator::bin_index(double alpha_rad) const {
  if (!(alpha_rad >= params_.alpha_min_rad && alpha_rad < params_.alpha_max_rad)) return -1;
  const int i = static_cast<int>((alpha_rad - params_.alpha_min_rad) / params_.bin_width_rad);
  return std::clamp(i, 0, num_bins_ - 1);
}

double CzSlopeEstimator::update(double alpha_rad, double cz_per_m, double speed_mps) {
  constexpr double kSkipped = std::numeric_limits<double>::quiet_NaN();
  if (!params_ok_ || !std::isfinite(alpha_rad) || !std::isfinite(cz_per_m) ||
      !std::isfinite(speed_mps))
    return kSkipped;
  if (speed_mps < params_.min_speed_mps) {
    // The filter restarts at the next accepted sample rather than bridging the gap.
    filter_started_ = false;
    return kSkipped;
  }
  if (!filter_started_) {
    alpha_lpf_.reset(alpha_rad);
    filter_started_ = true;
  }
  const double alpha = alpha_lpf_.apply(alpha_rad);
  const int i = bin_index(alpha);
  if (i < 0) return kSkipped;
  Bin& b = bins_[static_cast<std::size_t>(i)];
  b.samples = std::min(b.samples + 1.0, params_.bin_memory_samples);
  const double w = 1.0 / b.samples;  // running mean, then exponential forgetting
  b.mean_alpha_rad += w * (alpha - b.mean_alpha_rad);
  b.mean_cz_per_m += w * (cz_per_m - b.mean_cz_per_m);
  return alpha;
}

CzSlopeEstimate CzSlopeEstimator::slope(double alpha_rad) const {
  CzSlopeEstimate e;
  if (!params_ok_ || !std::isfinite(alpha_rad)) return e;
  const double h = params_.half_width_rad;
  const int lo = std::max(0, static_cast<int>(std::floor((alpha_rad - h - params_.alpha_min_rad) /
                                                         params_.bin_width_rad)));
  const int hi =
      std::min(num_bins_ - 1, static_cast<int>(std::floor((alpha_rad + h - params_.alpha_min_rad) /
                                                          params_.bin_width_rad)));
  // Weighted least squares c_z = c0 + s alpha over the learnt bins in the neighbourhood; a bin's
  // weight is its sample count (its mean's confidence), in centred sums for conditioning.
  const auto usable = [&](const Bin& b) {
    return b.samples >= params_.min_bin_samples && std::abs(b.mean_alpha_rad - alpha_rad) <= h;
  };
  double sw = 0.0, sa = 0.0, sc = 0.0;
  int used = 0;
  double a_min = alpha_rad, a_max = alpha_rad;
  for (int i = lo; i <= hi; ++i) {
    const Bin& b = bins_[static_cast<std::size_t>(i)];
    if (!usable(b)) continue;
    sw += b.samples;
    sa += b.samples * b.mean_alpha_rad;
    sc += b.samples * b.mean_cz_per_m;
    a_min = std::min(a_min, b.mean_alpha_rad);
    a_max = std::max(a_max, b.mean_alpha_rad);
    ++used;
  }
  e.bins_used = used;
  // The bins must spread over the neighbourhood, not crowd on one side of a point.
  if (used < params_.min_bins || a_max - a_min < 0.5 * h) return e;
  const double ma = sa / sw, mc = sc / sw;
  double saa = 0.0, sac = 0.0;
  for (int i = lo; i <= hi; ++i) {
    const Bin& b = bins_[static_cast<std::size_t>(i)];
    if (!usable(b)) continue;
    const double da = b.mean_alpha_rad - ma;
    saa += b.samples * da * da;
    sac += b.samples * da * (b.mean_cz_per_m - mc);
  }
  if (!(saa > 0.0)) return e;
  e.slope_per_m_rad = sac / saa;
  e.valid = std::isfinite(e.slope_per_m_rad);
  return e;
}

bool CzSlopeEstimator::curve_value(double alpha_rad, double* cz_per_m) const {
  const int c = params_ok_ && std::isfinite(alpha_rad) ? bin_index(alpha_rad) : -1;
  if (c < 0) return false;
  const Bin* below = nullptr;
  const Bin* above = nullptr;
  for (int i = std::max(0, c - 2); i <= std::min(num_bins_ - 1, c + 2); ++i) {
    const Bin& b = bins_[static_cast<std::size_t>(i)];
    if (b.samples < params_.min_bin_samples) continue;
    if (b.mean_alpha_rad <= alpha_rad &&
        (below == nullptr || b.mean_alpha_rad > below->mean_alpha_rad))
      below = &b;
    if (b.mean_alpha_rad > alpha_rad &&
        (above == nullptr || b.mean_alpha_rad < above->mean_alpha_rad))
      above = &b;
  }
  if (below == nullptr || above == nullptr) return false;
  const double span = above->mean_alpha_rad - below->mean_alpha_rad;
  if (!(span > 0.0 && span <= 2.0 * params_.bin_width_rad)) return false;
  const double w = (alpha_rad - below->mean_alpha_rad) / span;
  *cz_per_m = (1.0 - w) * below->mean_cz_per_m + w * above->mean_cz_per_m;
  return true;
}

double CzSlopeEstimator::carry_over_lag(double cz_filtered_per_m, double alpha_filtered_rad,
                                        double alpha_now_rad) const {
  double c_now = 0.0, c_filtered = 0.0;
  if (!curve_value(alpha_now_rad, &c_now) || !curve_value(alpha_filtered_rad, &c_filtered))
    return cz_filtered_per_m;
  return cz_filtered_per_m + (c_now - c_filtered);
}

bool CzSlopeEstimator::bin_value(double alpha_rad, double* cz_per_m) const {
  const int i = params_ok_ && std::isfinite(alpha_rad) ? bin_index(alpha_rad) : -1;
  if (i < 0) return false;
  const Bin& b = bins_[static_cast<std::size_t>(i)];
  if (b.samples < params_.min_bin_samples) return false;
  *cz_per_m = b.mean_cz_per_m;
  return true;
}

bool valid(const KappaSchedule& s) {
  return std::isfinite(s.fallback_per_m_rad) && positive(s.scale) &&
         std::isfinite(s.most_negative_per_m_rad) && std::isfinite(s.least_negative_per_m_rad) &&
         s.most_negative_per_m_rad <= s.least_negative_per_m_rad;
}

double mpc_kappa(const CzSlopeEstimate& e, const KappaSchedule& s) {
  if (!e.valid || !std::isfinite(e.slope_per_m_rad)) return s.fallback_per_m_rad;
  return std::clamp(s.scale * e.slope_per_m_rad, s.most_negative_per_m_rad,
                    s.least_negative_per_m_rad);
}

}  // namespace apflight::aero_estimator
