// SPDX-License-Identifier: BSD-3-Clause
#include "mixer/mixer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace apflight::mixer {
namespace {

// a0 x0 + a1 x1 <= b
struct HalfPlane {
  double a0 = 0.0;
  double a1 = 0.0;
  double b = 0.0;
};

// Maximises o0 x0 + o1 x1 over a bounded 2-D polygon by visiting every vertex (intersection of
// two constraint lines that satisfies all constraints to within tol). False if none is found.
template <std::size_t N>
bool maximise_2d(const std::array<HalfPlane, N>& h, double o0, double o1, double tol, double& x0,
                 double& x1) {
  bool found = false;
  double best = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = i + 1; j < N; ++j) {
      const double det = h[i].a0 * h[j].a1 - h[i].a1 * h[j].a0;
      const double scale =
          (std::abs(h[i].a0) + std::abs(h[i].a1)) * (std::abs(h[j].a0) + std::abs(h[j].a1));
      if (!(std::abs(det) > 1e-12 * scale)) continue;  // parallel (or a zero row)
      const double v0 = (h[i].b * h[j].a1 - h[i].a1 * h[j].b) / det;
      const double v1 = (h[i].a0 * h[j].b - h[i].b * h[j].a0) / det;
      bool feasible = std::isfinite(v0) && std::isfinite(v1);
      for (std::size_t m = 0; feasible && m < N; ++m) {
        const double slack_tol =
            tol + 1e-12 * (std::abs(h[m].a0) + std::abs(h[m].a1) + std::abs(h[m].b));
        feasible = h[m].a0 * v0 + h[m].a1 * v1 <= h[m].b + slack_tol;
      }
      if (!feasible) continue;
      const double value = o0 * v0 + o1 * v1;
      if (!found || value > best) {
        found = true;
        best = value;
        x0 = v0;
        x1 = v1;
      }
    }
  }
  return found;
}

}  // namespace

Eigen::Matrix4d effectiveness_matrix(const MixerConfig& c) {
  Eigen::Matrix4d b;
  const auto& s = c.spin_sign;
  b << 1.0, 1.0, 1.0, 1.0,                                             //
      c.c_m_m * s[0], c.c_m_m * s[1], c.c_m_m * s[2], c.c_m_m * s[3],  //
      c.d_z_m, -c.d_z_m, c.d_z_m, -c.d_z_m,                            //
      -c.d_y_m, -c.d_y_m, c.d_y_m, c.d_y_m;
  return b;
}

bool Mixer::configure(const MixerConfig& config) {
  const bool finite = std::isfinite(config.d_y_m) && std::isfinite(config.d_z_m) &&
                      std::isfinite(config.c_m_m) && std::isfinite(config.max_thrust_n) &&
                      std::isfinite(config.min_thrust_n);
  if (!finite || config.d_y_m <= 0.0 || config.d_z_m <= 0.0 || config.c_m_m <= 0.0) return false;
  if (config.min_thrust_n < 0.0 || config.max_thrust_n <= config.min_thrust_n) return false;
  // The collective shift of the desaturation needs every moment row to sum to zero, i.e. two
  // motors of each spin direction.
  double spin_sum = 0.0;
  for (double s : config.spin_sign) {
    if (s != 1.0 && s != -1.0) return false;
    spin_sum += s;
  }
  if (spin_sum != 0.0) return false;
  const Eigen::Matrix4d b = effectiveness_matrix(config);
  Eigen::FullPivLU<Eigen::Matrix4d> lu(b);
  if (!lu.isInvertible()) return false;  // e.g. the paper's printed spin pattern [1, 1, -1, -1]
  config_ = config;
  effectiveness_ = b;
  allocation_ = lu.inverse();
  return true;
}

MixerOutput Mixer::mix(const Wrench& demand_in) const {
  MixerOutput out;
  const double f_min = config_.min_thrust_n;
  const double f_max = config_.max_thrust_n;
  const double range = f_max - f_min;

  Wrench demand = demand_in;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(demand[i])) {
      demand[i] = 0.0;
      out.input_invalid = true;
    }
  }
  // Bound magnitudes far above anything reachable so the arithmetic below cannot overflow.
  // Thrust and Mx are limited independently; the tilt pair is scaled jointly (keeps direction).
  const double thrust_bound = 1e3 * 4.0 * f_max;
  const double moment_bound =
      thrust_bound * std::max({config_.d_y_m, config_.d_z_m, config_.c_m_m});
  Wrench limited = demand;
  limited[kThrust] = std::clamp(limited[kThrust], -thrust_bound, thrust_bound);
  limited[kMomentX] = std::clamp(limited[kMomentX], -moment_bound, moment_bound);
  const double tilt_mag = std::max(std::abs(limited[kMomentY]), std::abs(limited[kMomentZ]));
  if (tilt_mag > moment_bound) {
    limited[kMomentY] *= moment_bound / tilt_mag;
    limited[kMomentZ] *= moment_bound / tilt_mag;
  }

  // Fast path: the demand is feasible as a whole (the LP stages below would return it too).
  const MotorThrusts direct = allocation_ * limited;
  if (direct.minCoeff() >= f_min && direct.maxCoeff() <= f_max) {
    out.thrust_n = direct;
    out.achieved = effectiveness_ * direct;
    return out;  // no saturation flags
  }

  const MotorThrusts tilt =
      allocation_.col(kMomentY) * limited[kMomentY] + allocation_.col(kMomentZ) * limited[kMomentZ];
  const MotorThrusts spin = allocation_.col(kMomentX) * limited[kMomentX];
  const double collective_demand = limited[kThrust] * allocation_(0, kThrust);  // uniform column
  const double tol = 1e-9 * f_max;

  // 1. tilt fraction k; variables (k, lam), the collective eliminated: a collective exists iff
  //    every pairwise motor difference fits in the range.
  std::array<HalfPlane, 16> tilt_lp{};
  int n = 0;
  for (int i = 0; i < kNumMotors; ++i)
    for (int j = 0; j < kNumMotors; ++j)
      if (i != j) tilt_lp[n++] = {tilt[i] - tilt[j], spin[i] - spin[j], range};
  tilt_lp[n++] = {-1.0, 0.0, 0.0};
  tilt_lp[n++] = {1.0, 0.0, 1.0};
  tilt_lp[n++] = {0.0, -1.0, 0.0};
  tilt_lp[n++] = {0.0, 1.0, 1.0};
  double k = 0.0;
  double lam = 0.0;
  if (!maximise_2d(tilt_lp, 1.0, 0.0, tol, k, lam)) k = 0.0;  // (0, 0) is always feasible
  k = std::clamp(k, 0.0, 1.0);
  const MotorThrusts base = k * tilt;

  // 2. collective; variables (c, lam): the interval of collectives reachable with some lam.
  std::array<HalfPlane, 10> collective_lp{};
  for (int i = 0; i < kNumMotors; ++i) {
    collective_lp[2 * i] = {1.0, spin[i], f_max - base[i]};
    collective_lp[2 * i + 1] = {-1.0, -spin[i], base[i] - f_min};
  }
  collective_lp[8] = {0.0, -1.0, 0.0};
  collective_lp[9] = {0.0, 1.0, 1.0};
  double c_hi = 0.0;
  double c_lo = 0.0;
  double unused = 0.0;
  const bool hi_ok = maximise_2d(collective_lp, 1.0, 0.0, tol, c_hi, unused);
  const bool lo_ok = maximise_2d(collective_lp, -1.0, 0.0, tol, c_lo, unused);
  if (!hi_ok || !lo_ok || c_lo > c_hi) {
    // Only reachable through rounding at a degenerate vertex: collective range with lam = 0.
    c_lo = f_min - base.minCoeff();
    c_hi = std::max(c_lo, f_max - base.maxCoeff());
  }
  const double collective = std::clamp(collective_demand, c_lo, c_hi);

  // 3. spin fraction: the largest lam in [0, 1] that fits (the interval is non-empty by 2.).
  double lam_lo = 0.0;
  double lam_hi = 1.0;
  for (int i = 0; i < kNumMotors; ++i) {
    const double room_up = f_max - base[i] - collective;
    const double room_down = f_min - base[i] - collective;
    if (spin[i] > 0.0) {
      lam_hi = std::min(lam_hi, room_up / spin[i]);
      lam_lo = std::max(lam_lo, room_down / spin[i]);
    } else if (spin[i] < 0.0) {
      lam_hi = std::min(lam_hi, room_down / spin[i]);
      lam_lo = std::max(lam_lo, room_up / spin[i]);
    }
  }
  lam = std::clamp(std::max(lam_hi, lam_lo), 0.0, 1.0);
  const MotorThrusts f = base + collective * MotorThrusts::Ones() + lam * spin;

  // Rounding can leave a motor an ulp outside the range.
  out.thrust_n = f.cwiseMax(f_min).cwiseMin(f_max);
  out.achieved = effectiveness_ * out.thrust_n;

  // Saturation: the achieved axis differs from the (sanitised) demand by more than rounding.
  const Eigen::Vector4d scale(4.0 * f_max, 4.0 * f_max * config_.c_m_m, 4.0 * f_max * config_.d_z_m,
                              4.0 * f_max * config_.d_y_m);
  for (int i = 0; i < 4; ++i) {
    const double miss_tol = 1e-7 * scale[i];
    const double miss = demand[i] - out.achieved[i];
    out.saturation.upper[i] = miss > miss_tol;
    out.saturation.lower[i] = miss < -miss_tol;
  }
  return out;
}

}  // namespace apflight::mixer
