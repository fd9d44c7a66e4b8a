// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// apflight-gcs watch (a live terminal page) and record (every received sample as JSON lines,
// decoded generically from the message's ULog format description).
#include <cstdio>
#include <string>

#include "apflight_gcs/gcs_link.hpp"

namespace apflight::gcs {

// Prints the page (position, velocity, attitude, mode, MPC, c_z, estimator, link).
void print_page(const GcsLink& link, std::FILE* out);
// Runs watch for duration_s (0: until interrupted), refreshing at refresh_hz.
int watch(GcsLink& link, double duration_s, double refresh_hz, const bool& stop);
// One JSON object {"topic", "receive_us", fields...} for a received sample.
std::string to_json_line(const Received& r);
// Records every sample to path for duration_s (0: until interrupted). Returns the exit status.
int record(GcsLink& link, const std::string& path, double duration_s, const bool& stop);

}  // namespace apflight::gcs
