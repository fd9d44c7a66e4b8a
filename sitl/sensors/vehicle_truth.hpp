// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// True vehicle state the sensor models sample (filled from the plant's state and outputs).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>

namespace apflight::sitl::sensors {

struct VehicleTruth {
  std::uint64_t time_us = 0;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude_b_to_ned = Eigen::Quaterniond::Identity();
  Eigen::Vector3d body_rate_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d specific_force_b_mps2 = Eigen::Vector3d::Zero();
};

}  // namespace apflight::sitl::sensors
