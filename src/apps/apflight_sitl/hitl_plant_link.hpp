// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// apflight-sitl --hitl: the simulator's end of the HITL link. The simulated sensors' samples
// (sensor_imu, sensor_mag, sensor_baro, sensor_gnss on the simulator's bus) go out as
// HIL_SENSOR (one per IMU sample, with the magnetometer and barometer samples taken at the same
// instant) and HIL_GPS; HIL_ACTUATOR_CONTROLS from the board come back as dshot_frames for the
// plant's ESCs. Counts what the link carried and measures the round trip from a sample to the
// command computed from it. Sensor gaps are injected here (the samples are not sent).
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "hitl/hil_link.hpp"
#include "hitl/hil_sensors.hpp"
#include "work_queue/run_stats.hpp"

namespace apflight::sitl_app {

struct SensorGap {
  double at_s = 0.0;  // after the vehicle first holds its take-off height
  double duration_s = 0.0;
};
// "T:S" (both > 0, S <= 10 s). False with *error.
bool parse_sensor_gap(const std::string& text, SensorGap* gap, std::string* error);

struct PlantLinkStats {
  uint64_t samples_sent = 0;       // HIL_SENSOR frames
  uint64_t fixes_sent = 0;         // HIL_GPS frames
  uint64_t samples_withheld = 0;   // not sent: an injected gap
  uint64_t commands = 0;           // HIL_ACTUATOR_CONTROLS received and applied
  uint64_t commands_rejected = 0;  // not DShot values (non-finite, fractional, out of range)
  uint64_t commands_stale = 0;     // computed from a sample older than stale_after_us
  uint64_t board_heartbeats = 0;
};

// Takes the frames from the board that are not for the plant (the operator's replies).
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void on_frame(const mavlink::Frame& f, uint64_t now_us) = 0;
};

class PlantLink {
 public:
  // baud: of a serial link (the load is measured against it); stale_after_us: a command whose
  // newest sample is older than this when it arrives counts as computed from stale samples.
  bool open(const std::string& spec, int baud, uint64_t stale_after_us, std::string* error);
  const hitl::HilLink& link() const { return link_; }
  hitl::HilLink& link() { return link_; }  // others on the link send through it
  void set_frame_sink(FrameSink* sink) { sink_ = sink; }

  // After the vehicle published its samples for now_us: sends them (unless in a gap).
  void send_samples(uint64_t now_us, bool in_gap);
  // Takes what the board sent; the newest command is on dshot_frames for the plant.
  void receive(uint64_t now_us);
  bool board_heard() const { return stats_.board_heartbeats > 0 || stats_.commands > 0; }
  const PlantLinkStats& stats() const { return stats_; }
  // Link statistics for metrics.json over elapsed_s of flight.
  nlohmann::json to_json(double elapsed_s) const;

 private:
  void send_sample_frame(uint64_t now_us);

  hitl::HilLink link_;
  FrameSink* sink_ = nullptr;
  int baud_ = 0;
  uint64_t stale_after_us_ = 20'000;
  hitl::Home home_{geo::LocalProjection(0.0, 0.0), 0.0};
  PlantLinkStats stats_;
  wq::MicrosHistogram round_trip_;  // sample -> command computed from it, at the simulator
  hitl::SensorReading pending_;     // samples of this instant not yet sent
  bus::Subscription<msg::SensorImu> imu_sub_{0};
  bus::Subscription<msg::SensorMag> mag_sub_{0};
  bus::Subscription<msg::SensorBaro> baro_sub_{0};
  bus::Subscription<msg::SensorGnss> gnss_sub_{0};
  bus::Publication<msg::DshotFrames> frames_pub_{0};
};

}  // namespace apflight::sitl_app
