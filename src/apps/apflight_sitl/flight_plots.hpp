// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The figures of a flight: its ULog -> CSV (apflight-ulog) -> tools/plot_flight.py (matplotlib).
#include <string>

namespace apflight::sitl_app {

// The Python interpreter for the figures: $APFLIGHT_PYTHON if set, else the interpreter the build
// was configured with (CMake's APFLIGHT_PYTHON, where the set-up installs matplotlib) if it
// exists, else python3 on PATH.
std::string plot_interpreter();

// Writes the figures of the flight logged in out_dir (its .ulg) into out_dir. No log: nothing
// to plot, true. false with *error saying which step failed (a missing interpreter included).
bool make_flight_plots(const std::string& out_dir, std::string* error);

}  // namespace apflight::sitl_app
