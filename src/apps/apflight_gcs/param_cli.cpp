// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_gcs/param_cli.hpp"

#include "apflight_gcs/param_command.hpp"

namespace apflight::gcs {

void add_param_subcommand(CLI::App& app, ParamCli* cli) {
  cli->command = app.add_subcommand(
      "param",
      "read or change the vehicle's parameters at run time (ranges enforced; in the "
      "air only those module.yaml declares in_flight)");
  cli->command->require_subcommand(1);
  cli->command->add_subcommand("get", "print a parameter: value, type, range, in flight")
      ->add_option("name", cli->name, "parameter name")
      ->required();
  auto* set = cli->command->add_subcommand("set", "set a parameter; prints the value it took");
  set->add_option("name", cli->name, "parameter name")->required();
  set->add_option("value", cli->value, "new value")->required();
  cli->command->add_subcommand("list", "print every parameter and its value");
}

int run_param(GcsLink& link, const ParamCli& cli, double timeout_s) {
  const std::string what = cli.command->get_subcommands().front()->get_name();
  if (what == "get") return param_get(link, cli.name, timeout_s);
  if (what == "set") return param_set(link, cli.name, cli.value, timeout_s);
  return param_list(link, timeout_s);
}

}  // namespace apflight::gcs
