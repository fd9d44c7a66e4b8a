// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/link_budget.hpp"

#include <cmath>

#include "apflight/mavlink/messages.hpp"
#include "mavlink/frame.hpp"
#include "param/param.hpp"

namespace apflight::mavlink {

std::size_t stream_frame_bytes(Stream s) {
  switch (s) {
    case Stream::kHeartbeat: return frames_bytes<Heartbeat>();
    case Stream::kSysStatus: return frames_bytes<SysStatus, ExtendedSysState, BatteryStatus>();
    case Stream::kAttitude: return frames_bytes<Attitude, AttitudeQuaternion>();
    case Stream::kPosition: return frames_bytes<LocalPositionNed, GlobalPositionInt>();
    case Stream::kGps: return frames_bytes<GpsRawInt>();
    case Stream::kHud: return frames_bytes<VfrHud>();
    case Stream::kCount: break;
  }
  return 0;
}

std::array<double, StreamSchedule::kCount> configured_stream_rates_hz() {
  std::array<double, StreamSchedule::kCount> r{};
  auto at = [&r](Stream s) -> double& { return r[static_cast<std::size_t>(s)]; };
  at(Stream::kHeartbeat) = 1.0;
  at(Stream::kSysStatus) = param::get(param::Id::MAV_RATE_SYS);
  at(Stream::kAttitude) = param::get(param::Id::MAV_RATE_ATT);
  at(Stream::kPosition) = param::get(param::Id::MAV_RATE_POS);
  at(Stream::kGps) = param::get(param::Id::MAV_RATE_GPS);
  at(Stream::kHud) = param::get(param::Id::MAV_RATE_HUD);
  return r;
}

LinkBudget link_budget(const std::array<double, StreamSchedule::kCount>& rates_hz, int baud) {
  LinkBudget b;
  b.capacity_bytes_per_s = baud > 0 ? baud / 10.0 : 0.0;
  for (int i = 0; i < StreamSchedule::kCount; ++i) {
    const double r = rates_hz[static_cast<std::size_t>(i)];
    if (std::isfinite(r) && r > 0.0)
      b.needed_bytes_per_s += r * static_cast<double>(stream_frame_bytes(static_cast<Stream>(i)));
  }
  return b;
}

}  // namespace apflight::mavlink
