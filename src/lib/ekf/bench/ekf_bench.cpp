// SPDX-License-Identifier: BSD-3-Clause
// BM_EkfPredict: one IMU step (strapdown + 16x16 covariance prediction, no fusion due).
// BM_EkfFuseGnss: one GNSS position + velocity fusion (two 3-D Joseph-form updates) plus the
// output re-propagation through the IMU buffer that a correction triggers.
// The filter is first run 20 s on the simulated flight so the state is realistic.
// BM_EkfFuseGnss measures only the update() call in thread CPU time (manual time: the
// per-iteration filter copy is excluded; includes ~0.1 us of clock reads);
// fusion cost ~= FuseGnss - Predict.
#include <benchmark/benchmark.h>

#include <time.h>

#include "../test/truth_sim.hpp"
#include "constants/constants.hpp"
#include "ekf/ekf.hpp"

namespace {

using apflight::ekf::Ekf;
using apflight::ekf::GnssSample;
using apflight::ekf::ImuSample;
using apflight::ekf::test::Scenario;
using apflight::ekf::test::SimConfig;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Ekf warmedUpFilter(const SimConfig& sim) {
  apflight::ekf::EkfConfig config = apflight::ekf::test::matchedEkfConfig(sim);
  config.fake_pos_interval_s = 1e9;  // no pseudo fusion while BM_EkfPredict runs unaided
  Ekf ekf(config);
  Scenario scenario(sim);
  while (scenario.step(ekf)) {
  }
  return ekf;
}

void BM_EkfPredict(benchmark::State& state) {
  SimConfig sim;
  sim.duration_s = 20.0;
  sim.baro_rate_hz = 1e-3;  // keep sensor fusion out of the measured loop
  sim.mag_rate_hz = 1e-3;
  Ekf ekf = warmedUpFilter(sim);
  ImuSample imu;
  imu.time_us = ekf.output().time_us;
  imu.gyro_radps = ekf.output().rate_body_radps;
  imu.accel_mps2 = ekf.output().specific_force_body_mps2;
  for (auto _ : state) {
    imu.time_us += 2500;
    ekf.update(imu);
    benchmark::DoNotOptimize(ekf.output());
  }
}
BENCHMARK(BM_EkfPredict);

void BM_EkfFuseGnss(benchmark::State& state) {
  SimConfig sim;
  sim.duration_s = 20.0;
  sim.gnss_outage_start_s = 19.6;  // GNSS buffer empty at the end: only our fix is due
  sim.gnss_outage_end_s = 30.0;
  const Ekf warm = warmedUpFilter(sim);
  ImuSample imu;
  imu.gyro_radps = warm.output().rate_body_radps;
  imu.accel_mps2 = warm.output().specific_force_body_mps2;
  for (auto _ : state) {
    Ekf ekf = warm;  // fresh copy: every iteration fuses the same fix into the same state
    imu.time_us = warm.output().time_us + 2500;
    GnssSample g;
    g.time_us = warm.status().horizon_time_us + 2500;
    const Eigen::Vector3d& lever = warm.config().gnss_antenna_pos_body_m;
    g.pos_ned_m = apflight::ekf::gnss_position_model(warm.horizon_state(), lever).predicted;
    g.vel_ned_mps =
        apflight::ekf::gnss_velocity_model(warm.horizon_state(), imu.gyro_radps, lever).predicted;
    g.pos_std_m.setConstant(0.02);
    g.vel_std_mps.setConstant(0.05);
    ekf.push_gnss(g);
    // Manual time (thread CPU time, robust on a shared machine): only the update() call is
    // measured, not the copy and set-up above.
    const double t0 = threadCpuSeconds();
    ekf.update(imu);  // predict + the due GNSS fusion + output re-propagation
    benchmark::DoNotOptimize(ekf.output());
    state.SetIterationTime(threadCpuSeconds() - t0);
    if (ekf.status().gnss_pos.accepted != warm.status().gnss_pos.accepted + 1 ||
        ekf.status().gnss_vel.accepted != warm.status().gnss_vel.accepted + 1) {
      state.SkipWithError("GNSS sample was not fused");
      break;
    }
  }
}
BENCHMARK(BM_EkfFuseGnss)->UseManualTime();

}  // namespace

namespace {

// One strapdown step of the nominal state (the unit of the output re-propagation).
void BM_EkfPropagateNominal(benchmark::State& state) {
  apflight::ekf::NominalState x;
  const apflight::ekf::ImuDelta imu{0, Eigen::Vector3d(0.1, -0.2, 0.5),
                                    Eigen::Vector3d(9.8, 0.3, -0.2), 0.0025};
  for (auto _ : state) {
    x = apflight::ekf::propagate_nominal(x, imu, apflight::kGravity_mps2);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_EkfPropagateNominal);

}  // namespace
