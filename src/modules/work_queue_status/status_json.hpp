// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The work-queue status table (every item: rate, run time, latency, jitter, deadline misses) as
// JSON rows, for the flight binaries' reports (apflight-sitl's metrics.json, apflight
// --status-json).
#include <nlohmann/json.hpp>

namespace apflight::work_queue_status {

nlohmann::json status_json();

}  // namespace apflight::work_queue_status
