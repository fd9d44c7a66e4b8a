// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The `param` subcommand of apflight-gcs: get NAME | set NAME VALUE | list.
#include <CLI/CLI.hpp>

#include <string>

#include "apflight_gcs/gcs_link.hpp"

namespace apflight::gcs {

struct ParamCli {
  CLI::App* command = nullptr;
  std::string name;
  std::string value;
};

void add_param_subcommand(CLI::App& app, ParamCli* cli);
// The exit status of the chosen param subcommand (0 done, 1 refused or no answer, 2 bad input).
int run_param(GcsLink& link, const ParamCli& cli, double timeout_s);

}  // namespace apflight::gcs
