// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_sitl/flight_plots.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "process/run_process.hpp"

namespace apflight::sitl_app {

namespace fs = std::filesystem;

std::string plot_interpreter() {
  const char* env = std::getenv("APFLIGHT_PYTHON");
  if (env != nullptr && env[0] != '\0') return env;
  if (access(APFLIGHT_CONFIGURED_PYTHON, X_OK) == 0) return APFLIGHT_CONFIGURED_PYTHON;
  return "python3";
}

bool make_flight_plots(const std::string& out_dir, std::string* error) {
  std::error_code ec;
  std::string ulog;
  for (const auto& e : fs::directory_iterator(out_dir, ec)) {
    if (e.path().extension() == ".ulg") ulog = e.path().string();
  }
  if (ulog.empty()) return true;
  const std::string csv = out_dir + "/csv";
  fs::create_directories(csv, ec);
  const process::ProcessResult to_csv =
      process::run_process({std::string(APFLIGHT_BIN_DIR) + "/apflight-ulog", "csv", ulog, csv});
  if (!to_csv.ok()) {
    *error = "ULog to CSV: " + to_csv.error;
    return false;
  }
  const std::string python = plot_interpreter();
  const process::ProcessResult plot = process::run_process(
      {python, std::string(APFLIGHT_SOURCE_DIR) + "/tools/plot_flight.py", out_dir});
  if (!plot.ok()) {
    *error = "figures: " + plot.error +
             (plot.started ? "" : " (set APFLIGHT_PYTHON to a Python 3 with matplotlib)");
    return false;
  }
  return true;
}

}  // namespace apflight::sitl_app
