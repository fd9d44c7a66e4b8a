// SPDX-License-Identifier: BSD-3-Clause
// estimator: runs the EKF on every IMU sample (a callback on sensor_imu, estimator queue) and
// publishes vehicle_state and estimator_status, then the wind estimate (wind_estimate) and the
// c_z estimate (aero_estimate) on the air-relative velocity. EST_SOURCE = 1 replaces the state
// estimate by the simulator's ground truth for controller-only studies (the wind is still
// estimated).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "aero_estimator/angle_of_attack.hpp"
#include "aero_estimator/cz_estimator.hpp"
#include "aero_estimator/cz_slope_estimator.hpp"
#include "apflight/msg/topics.hpp"
#include "bus/field_vector.hpp"
#include "bus/topic.hpp"
#include "ekf/ekf.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "wind_estimator/wind_estimator.hpp"
#include "work_queue/work_queue.hpp"
#include "work_queue_status/thread_options.hpp"

namespace apflight::estimator {

namespace {

ekf::EkfConfig config_from_params() {
  ekf::EkfConfig c;
  c.gyro_noise_radps_rthz = param::get(param::Id::EKF_GYR_NOISE);
  c.accel_noise_mps2_rthz = param::get(param::Id::EKF_ACC_NOISE);
  c.fusion_delay_s = param::get(param::Id::EKF_GNSS_DELAY);
  c.gnss_pos_gate = param::get(param::Id::EKF_GNSS_GATE);
  c.gnss_vel_gate = param::get(param::Id::EKF_GNSS_GATE);
  c.mag_declination_rad = param::get(param::Id::EKF_MAG_DECL);
  c.mag_inclination_rad = param::get(param::Id::EKF_MAG_INCL);
  return c;
}

template <class V>
void put3(const V& v, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}
template <class V>
void put3f(const V& v, float* out) {
  for (int i = 0; i < 3; ++i) out[i] = static_cast<float>(v[i]);
}

wind_estimator::WindEstimatorParams wind_params_from_params(double imu_rate_hz) {
  wind_estimator::WindEstimatorParams p;
  p.imu_period_s = 1.0 / imu_rate_hz;
  p.decimation_samples = std::max(1, static_cast<int>(std::lround(0.05 * imu_rate_hz)));
  p.lateral_force_noise_mps2 = param::get(param::Id::WND_ACC_NOISE);
  p.wind_random_walk_mps_rts = param::get(param::Id::WND_RW);
  p.initial_gain_per_m = param::get(param::Id::WND_K0);
  p.min_airspeed_mps = param::get(param::Id::WND_V_MIN);
  p.valid_std_mps = param::get(param::Id::WND_STD_OK);
  p.max_wind_mps = param::get(param::Id::WND_MAX);
  p.airspeed_noise_mps = param::get(param::Id::WND_ASPD_NOISE);
  return p;
}

constexpr std::uint8_t kAccelClipBits = 0x07;  // sensor_imu clip_mask: accelerometer x, y, z
static_assert(msg::EstimatorStatus::HEALTH_OK == static_cast<int>(ekf::EkfHealth::kOk) &&
              msg::EstimatorStatus::HEALTH_DEGRADED ==
                  static_cast<int>(ekf::EkfHealth::kDegraded) &&
              msg::EstimatorStatus::HEALTH_INVALID == static_cast<int>(ekf::EkfHealth::kInvalid));

}  // namespace

class Estimator final : public module::Module, public wq::WorkItem {
 public:
  Estimator() : WorkItem("estimator", wq::QueueId::kEstimator) {}
  const char* name() const override { return "estimator"; }

  bool start(const module::StartContext&) override {
    use_truth_ = param::get_int(param::Id::EST_SOURCE) == 1;
    ekf_ = ekf::Ekf(config_from_params());
    if (ekf_.config_error() != nullptr) {
      std::fprintf(stderr, "estimator: invalid EKF configuration: %s\n", ekf_.config_error());
      return false;
    }
    aero_estimator::CzEstimatorParams cp;
    cp.cutoff_hz = param::get(param::Id::AER_CUTOFF_HZ);
    cp.speed_offset_mps = param::get(param::Id::AER_V0);
    cz_ = aero_estimator::CzEstimator(cp);
    if (!cz_.params_valid()) {
      std::fprintf(stderr, "estimator: invalid c_z estimator parameters\n");
      return false;
    }
    aero_estimator::CzSlopeEstimatorParams sp;
    sp.sample_rate_hz = cp.sample_rate_hz;
    sp.cutoff_hz = cp.cutoff_hz;
    cz_slope_ = aero_estimator::CzSlopeEstimator(sp);
    if (!cz_slope_.params_valid()) {
      std::fprintf(stderr, "estimator: invalid c_z slope estimator parameters\n");
      return false;
    }
    lag_compensation_ = param::get_bool(param::Id::AER_LAG_COMP);
    // The whole curve is computed only for an MPC that reads it (MPC_KAPPA_CRV).
    publish_curve_ = param::get_bool(param::Id::MPC_KAPPA_CRV);
    wind_enabled_ = param::get_bool(param::Id::WND_EN);
    wind_ = wind_estimator::WindEstimator(wind_params_from_params(cp.sample_rate_hz));
    if (!wind_.params_valid()) {
      std::fprintf(stderr, "estimator: invalid WND_* parameters\n");
      return false;
    }
    set_nominal_interval_us(work_queue_status::inner_loop_period_us());  // one run per IMU sample
    return ScheduleOnPublish(bus::topic_storage<msg::SensorImu>(), 0);
  }

  void print_status(std::FILE* out) const override {
    const ekf::EkfStatus& s = ekf_.status();
    std::fprintf(out, "estimator: %s, init %d, gnss %u/%u accepted/rejected, dead reckoning %d\n",
                 use_truth_ ? "ground truth" : "ekf", s.initialized, s.gnss_pos.accepted,
                 s.gnss_pos.rejected, s.dead_reckoning);
  }

 private:
  void Run() override {
    msg::SensorImu imu{};
    bool got_imu = false;
    while (imu_sub_.update(&imu)) {
      got_imu = true;
      if (!use_truth_) {
        ekf::ImuSample s;
        s.time_us = imu.timestamp_sample;
        s.gyro_radps = msg::to_eigen(imu.gyro_radps).cast<double>();
        s.accel_mps2 = msg::to_eigen(imu.accel_mps2).cast<double>();
        s.accel_clipped = (imu.clip_mask & kAccelClipBits) != 0;
        // Aiding samples that arrived since the last IMU sample go in first (time-ordered buffers).
        push_aiding();
        ekf_.update(s);
      }
    }
    if (!got_imu) return;
    msg::CommanderStatus vs{};
    if (status_sub_.copy(&vs)) {
      // On the ground before take-off and after landing: lets the EKF hold position tightly.
      ekf_.set_on_ground(vs.nav_state == msg::CommanderStatus::NAV_DISARMED ||
                         vs.nav_state == msg::CommanderStatus::NAV_ARMED);
    }
    if (use_truth_) {
      publish_truth(imu);
    } else {
      publish_estimate(imu);
    }
    const Eigen::Vector3d air_velocity =
        msg::to_eigen(last_state_.velocity_mps) - update_wind(last_state_);
    publish_aero(last_state_, air_velocity);
    // The whole curve at the MPC's rate (it reads it once per solve).
    constexpr int kCurveDivider = 8;  // 400 Hz IMU -> 50 Hz
    if (publish_curve_ && ++curve_counter_ >= kCurveDivider) {
      curve_counter_ = 0;
      publish_slope_curve(last_state_.timestamp);
    }
  }

  void publish_slope_curve(uint64_t timestamp_us) {
    msg::CzSlopeCurve c{};
    c.timestamp = timestamp_us;
    constexpr int kCapacity = static_cast<int>(sizeof(c.valid) / sizeof(c.valid[0]));
    const int n = std::min(cz_slope_.num_bins(), kCapacity);
    c.num_bins = static_cast<uint8_t>(n);
    c.alpha_min_rad = cz_slope_.alpha_min_rad();
    c.bin_width_rad = cz_slope_.bin_width_rad();
    for (int i = 0; i < n; ++i) {
      const aero_estimator::CzSlopeEstimate e = cz_slope_.slope(cz_slope_.bin_centre_rad(i));
      c.valid[i] = e.valid ? 1 : 0;
      c.slope_per_m_rad[i] = e.valid ? static_cast<float>(e.slope_per_m_rad) : 0.0f;
    }
    curve_pub_.publish(c);
  }

  // The wind estimate on this sample, published; returns the wind the air-relative models use
  // (zero with WND_EN = 0 or before the estimate is in use: the paper's wind-free assumption).
  Eigen::Vector3d update_wind(const msg::VehicleState& v) {
    msg::SensorAirspeed as{};
    while (airspeed_sub_.update(&as))
      wind_.add_airspeed_sample(static_cast<double>(as.indicated_airspeed_mps));
    wind_estimator::WindInput in;
    in.attitude = Eigen::Quaterniond(v.q[0], v.q[1], v.q[2], v.q[3]);
    in.velocity_ned_mps = msg::to_eigen(v.velocity_mps);
    in.specific_force_b_mps2 = msg::to_eigen(v.specific_force_mps2);
    in.state_valid = v.attitude_valid && v.velocity_valid;
    wind_.add_imu_sample(in);
    const wind_estimator::WindEstimate& e = wind_.estimate();
    const Eigen::Vector3d model_wind = wind_enabled_
                                           ? wind_.model_wind_ned_mps(in.velocity_ned_mps.norm())
                                           : Eigen::Vector3d::Zero();
    msg::WindEstimate w{};
    w.timestamp = v.timestamp;
    put3(e.wind_ned_mps, w.wind_ned_mps);
    put3(model_wind, w.model_wind_ned_mps);
    w.wind_variance_m2ps2[0] = static_cast<float>(e.covariance_m2ps2(0, 0));
    w.wind_variance_m2ps2[1] = static_cast<float>(e.covariance_m2ps2(1, 1));
    w.wind_variance_m2ps2[2] = static_cast<float>(e.covariance_m2ps2(0, 1));
    w.side_force_gain_per_m = static_cast<float>(e.side_force_gain_per_m);
    w.airspeed_mps = static_cast<float>(e.airspeed_mps);
    w.use_weight = static_cast<float>(wind_enabled_ ? e.use_weight : 0.0);
    w.lateral_innov_mps2 = static_cast<float>(e.lateral_innovation_mps2);
    w.lateral_test_ratio = static_cast<float>(e.lateral_test_ratio);
    w.airspeed_innov_mps = static_cast<float>(e.airspeed_innovation_mps);
    w.airspeed_test_ratio = static_cast<float>(e.airspeed_test_ratio);
    w.fused = e.fused;
    w.rejected = e.rejected;
    w.resets = e.resets;
    w.valid = e.valid;
    w.in_use = e.in_use;
    w.pitot_in_use = e.pitot_in_use;
    w.pitot_failed = e.pitot_failed;
    wind_pub_.publish(w);
    return model_wind;
  }

  // c_z = a_p,Bz / V^2 on the estimate's specific force, at the IMU rate (paper Sec. IV-C), V
  // the airspeed |v - w| with the wind the models use (the ground speed while there is none).
  void publish_aero(const msg::VehicleState& v, const Eigen::Vector3d& air_velocity_ned) {
    const double speed = air_velocity_ned.norm();
    const aero_estimator::CzEstimate e = cz_.update(v.specific_force_mps2[2], speed);
    msg::AeroEstimate a{};
    a.timestamp = v.timestamp;
    a.c_z = e.cz_per_m;
    a.specific_force_z_mps2 = cz_.filtered_force_bz_mps2();
    a.airspeed_mps = speed;
    a.valid = !e.params_invalid && v.velocity_valid;
    a.clamped = e.clamped;
    // The c_z(alpha) curve learns only from valid, unclamped estimates; its slope is taken at the
    // filtered alpha, or at the raw one while the learning skips slow samples (the curve is a
    // property of the airframe, not of the speed), so the MPC's kappa stays continuous.
    const Eigen::Quaterniond q(v.q[0], v.q[1], v.q[2], v.q[3]);
    const double alpha_raw =
        aero_estimator::angle_of_attack_rad(q.normalized(), air_velocity_ned, std::nan(""), 1.0);
    const double alpha = a.valid && !e.clamped && v.attitude_valid
                             ? cz_slope_.update(alpha_raw, e.cz_per_m, speed)
                             : std::nan("");
    const double alpha_q = std::isfinite(alpha) ? alpha : alpha_raw;
    const aero_estimator::CzSlopeEstimate slope = cz_slope_.slope(alpha_q);
    // Nothing non-finite on the bus: an undefined alpha is flagged instead.
    a.alpha_valid = std::isfinite(alpha_q);
    a.alpha_rad = a.alpha_valid ? alpha_q : 0.0;
    a.cz_alpha_slope_valid = slope.valid && a.valid;
    a.cz_alpha_slope_per_m_rad = slope.valid ? slope.slope_per_m_rad : 0.0;
    // The MPC's initial c_z belongs with its initial (present) alpha, not the filtered one.
    a.c_z_now = lag_compensation_ ? cz_slope_.carry_over_lag(a.c_z, alpha, alpha_raw) : a.c_z;
    aero_pub_.publish(a);
  }

  void push_aiding() {
    msg::SensorGnss g{};
    while (gnss_sub_.update(&g)) {
      if (g.fix_type < msg::SensorGnss::FIX_3D) continue;
      ekf::GnssSample s;
      s.time_us = g.timestamp_sample;
      s.pos_ned_m = msg::to_eigen(g.position_m);
      s.vel_ned_mps = msg::to_eigen(g.velocity_mps).cast<double>();
      s.pos_std_m.setConstant(static_cast<double>(g.position_std_m));
      s.vel_std_mps.setConstant(static_cast<double>(g.velocity_std_mps));
      ekf_.push_gnss(s);
    }
    msg::SensorBaro b{};
    while (baro_sub_.update(&b))
      ekf_.push_baro({b.timestamp_sample, static_cast<double>(b.altitude_m)});
    msg::SensorMag m{};
    while (mag_sub_.update(&m)) {
      ekf::MagSample s;
      s.time_us = m.timestamp_sample;
      s.field_body = msg::to_eigen(m.field_gauss).cast<double>();
      ekf_.push_mag(s);
    }
  }

  void publish_estimate(const msg::SensorImu& imu) {
    const ekf::EkfOutput& o = ekf_.output();
    const ekf::EkfStatus& st = ekf_.status();
    msg::VehicleState v{};
    v.timestamp = time::now_us();
    v.timestamp_sample = imu.timestamp_sample;
    put3(o.pos_ned_m, v.position_m);
    put3(o.vel_ned_mps, v.velocity_mps);
    v.q[0] = o.att.w();
    v.q[1] = o.att.x();
    v.q[2] = o.att.y();
    v.q[3] = o.att.z();
    put3(o.rate_body_radps, v.angular_velocity_radps);
    put3(o.specific_force_body_mps2, v.specific_force_mps2);
    put3f(o.pos_std_m, v.position_std_m);
    put3f(o.vel_std_mps, v.velocity_std_mps);
    put3f(o.att_std_rad, v.attitude_std_rad);
    v.attitude_valid = st.attitude_valid;
    v.velocity_valid = st.velocity_valid;
    v.position_valid = st.position_valid;
    v.dead_reckoning = st.dead_reckoning;
    state_pub_.publish(v);
    last_state_ = v;

    msg::EstimatorStatus es{};
    es.timestamp = v.timestamp;
    put3f(st.gnss_pos.innovation, es.gnss_pos_innov_m);
    put3f(st.gnss_vel.innovation, es.gnss_vel_innov_mps);
    es.baro_innov_m = static_cast<float>(st.baro.innovation[0]);
    es.mag_innov = static_cast<float>(st.mag.innovation[0]);
    es.gnss_pos_test_ratio = static_cast<float>(st.gnss_pos.test_ratio);
    es.gnss_vel_test_ratio = static_cast<float>(st.gnss_vel.test_ratio);
    es.baro_test_ratio = static_cast<float>(st.baro.test_ratio);
    es.mag_test_ratio = static_cast<float>(st.mag.test_ratio);
    es.gnss_accepted = st.gnss_pos.accepted;
    es.gnss_rejected = st.gnss_pos.rejected;
    es.baro_accepted = st.baro.accepted;
    es.baro_rejected = st.baro.rejected;
    es.mag_accepted = st.mag.accepted;
    es.mag_rejected = st.mag.rejected;
    es.imu_rejected = st.imu_rejected_nan + st.imu_rejected_time;
    es.innovation_nis_lpf = static_cast<float>(st.innovation_nis_lpf);
    const ekf::NominalState& x = ekf_.horizon_state();
    put3f(x.gyro_bias_radps, es.gyro_bias_radps);
    put3f(x.accel_bias_mps2, es.accel_bias_mps2);
    es.baro_bias_m = static_cast<float>(x.baro_bias_m);
    es.accel_clipped = st.accel_clipped;
    es.bias_adaptations = st.bias_adaptations;
    es.gnss_resets = st.gnss_resets;
    es.baro_resets = st.baro_resets;
    es.health = static_cast<std::uint8_t>(st.health);
    es.bias_adapting = st.bias_adapting;
    es.accel_clipping = st.accel_clipping;
    es.initialised = st.initialized;
    es.dead_reckoning = st.dead_reckoning;
    status_pub_.publish(es);
  }

  void publish_truth(const msg::SensorImu& imu) {
    msg::SimGroundTruth gt{};
    if (!truth_sub_.copy(&gt)) return;
    msg::VehicleState v{};
    v.timestamp = time::now_us();
    v.timestamp_sample = imu.timestamp_sample;
    std::memcpy(v.position_m, gt.position_m, sizeof(v.position_m));
    std::memcpy(v.velocity_mps, gt.velocity_mps, sizeof(v.velocity_mps));
    std::memcpy(v.q, gt.q, sizeof(v.q));
    std::memcpy(v.angular_velocity_radps, gt.angular_velocity_radps,
                sizeof(v.angular_velocity_radps));
    std::memcpy(v.specific_force_mps2, gt.specific_force_mps2, sizeof(v.specific_force_mps2));
    v.attitude_valid = v.velocity_valid = v.position_valid = true;
    state_pub_.publish(v);
    last_state_ = v;
  }

  bool use_truth_ = false;
  ekf::Ekf ekf_;
  aero_estimator::CzEstimator cz_;
  aero_estimator::CzSlopeEstimator cz_slope_;
  bool wind_enabled_ = true;
  bool lag_compensation_ = false;
  wind_estimator::WindEstimator wind_;
  bus::Publication<msg::WindEstimate> wind_pub_{0};
  bus::Subscription<msg::SensorAirspeed> airspeed_sub_{0};
  msg::VehicleState last_state_{};
  bus::Publication<msg::AeroEstimate> aero_pub_{0};
  bus::Publication<msg::CzSlopeCurve> curve_pub_{0};
  int curve_counter_ = 0;
  bool publish_curve_ = false;
  bus::Subscription<msg::SensorImu> imu_sub_{0};
  bus::Subscription<msg::SensorGnss> gnss_sub_{0};
  bus::Subscription<msg::SensorBaro> baro_sub_{0};
  bus::Subscription<msg::SensorMag> mag_sub_{0};
  bus::Subscription<msg::SimGroundTruth> truth_sub_{0};
  bus::Subscription<msg::CommanderStatus> status_sub_{0};
  bus::Publication<msg::VehicleState> state_pub_{0};
  bus::Publication<msg::EstimatorStatus> status_pub_{0};
};

}  // namespace apflight::estimator

APFLIGHT_MODULE(estimator, apflight::estimator::Estimator)
