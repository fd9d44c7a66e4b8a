// SPDX-License-Identifier: BSD-3-Clause
#include "work_queue_status/status_json.hpp"

#include "work_queue/work_queue.hpp"

namespace apflight::work_queue_status {

nlohmann::json status_json() {
  wq::StatusRow rows[64];
  const int n = wq::WorkQueueManager::instance().collect_status(rows, 64);
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    const wq::StatusRow& r = rows[i];
    a.push_back({{"queue", r.queue},
                 {"item", r.item},
                 {"nominal_rate_hz", r.nominal_rate_hz},
                 {"rate_hz", r.measured_rate_hz},
                 {"runs", r.runs},
                 {"run_mean_us", r.run_mean_us},
                 {"run_max_us", r.run_max_us},
                 {"latency_p99_us", r.latency_p99_us},
                 {"jitter_p99_us", r.jitter_p99_us},
                 {"jitter_max_us", r.jitter_max_us},
                 {"deadline_misses", r.deadline_misses},
                 {"coalesced", r.coalesced}});
  }
  return a;
}

}  // namespace apflight::work_queue_status
