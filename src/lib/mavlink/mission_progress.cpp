// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/mission_progress.hpp"

#include <algorithm>
#include <cmath>

#include "geo/local_projection.hpp"
#include "mavlink/mav_enums.hpp"
#include "planner/scenario.hpp"

namespace apflight::mavlink {

void MissionProgress::start(const MissionItemInt* items, int count, const Home& home) {
  const geo::LocalProjection proj(home.latitude_deg, home.longitude_deg);
  const Eigen::Vector3d default_box_m = planner::Scenario{}.corridor_half_size_m;
  point_count_ = 0;
  next_ = 0;
  item_count_ = static_cast<uint16_t>(std::clamp(count, 0, kMaxItems));
  active_ = true;
  for (int i = 0; i < item_count_; ++i) {
    const MissionItemInt& it = items[i];
    const bool positioned = it.x != 0 || it.y != 0;
    Point p;
    p.seq = static_cast<uint16_t>(i);
    p.half_size_m = default_box_m + Eigen::Vector3d::Constant(kTrackingMargin_m);
    const double z = static_cast<double>(it.z);
    const double height_m = relative_altitude(it.frame) ? z : z - home.altitude_m;
    if (it.command == kCmdNavTakeoff) {
      p.ned_m = Eigen::Vector3d(0.0, 0.0, -height_m);
      p.at_start = true;
    } else if ((it.command == kCmdNavWaypoint || it.command == kCmdNavLoiterTime ||
                it.command == kCmdNavLand) &&
               positioned) {
      double north_m = 0.0, east_m = 0.0;
      proj.to_local({it.x * 1e-7, it.y * 1e-7}, &north_m, &east_m);
      // NAV_LAND is reached over its point at the height it lands from.
      const double down_m = it.command == kCmdNavLand && point_count_ > 0
                                ? points_[static_cast<std::size_t>(point_count_ - 1)].ned_m.z()
                                : -height_m;
      p.ned_m = Eigen::Vector3d(north_m, east_m, down_m);
      if (it.command == kCmdNavWaypoint && it.param2 > 0.0F && std::isfinite(it.param2)) {
        const double w = static_cast<double>(it.param2) + kTrackingMargin_m;
        p.half_size_m.x() = w;
        p.half_size_m.y() = w;
      }
    } else {
      continue;  // no position: DO_CHANGE_SPEED, NAV_LAND at the previous point
    }
    if (!p.ned_m.allFinite()) continue;
    points_[static_cast<std::size_t>(point_count_++)] = p;
  }
}

bool MissionProgress::update(const Eigen::Vector3d& position_ned_m, uint16_t* reached_seq) {
  if (!active_ || next_ >= point_count_ || !position_ned_m.allFinite()) return false;
  const Point& p = points_[static_cast<std::size_t>(next_)];
  const bool inside =
      ((position_ned_m - p.ned_m).cwiseAbs().array() <= p.half_size_m.array()).all();
  if (!p.at_start && !inside) return false;
  *reached_seq = p.seq;
  ++next_;
  return true;
}

uint16_t MissionProgress::current_seq() const {
  if (next_ < point_count_) return points_[static_cast<std::size_t>(next_)].seq;
  return item_count_;
}

}  // namespace apflight::mavlink
