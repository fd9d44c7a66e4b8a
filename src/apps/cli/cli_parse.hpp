// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Command-line parsing shared by the apflight programs: the documented exit status is 0 after
// --help, 2 for any bad input (a missing or unknown subcommand, a bad option or value), never
// CLI11's own codes (106 for a missing subcommand, 105 for a failed check, ...). --help shows
// each option's default.
#include <CLI/CLI.hpp>

namespace apflight::cli {

inline constexpr int kNotDone = -1;

// Before adding options: every option added afterwards prints its default in --help.
inline void show_defaults(CLI::App& app) {
  app.option_defaults()->always_capture_default();
}

// Parses argv; returns kNotDone when the program is to go on, else the exit status to return
// (CLI11 has printed the help or the error).
inline int parse(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return kNotDone;
}

}  // namespace apflight::cli
