// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// apflight-gcs param get|set|list: the vehicle's parameters at run time over DDS
// (parameter_request / parameter_value, answered by the param_server module).
// Each returns the exit status: 0 done, 1 refused or no answer, 2 bad input.
#include <string>

#include "apflight_gcs/gcs_link.hpp"

namespace apflight::gcs {

int param_get(GcsLink& link, const std::string& name, double timeout_s);
// value_text is parsed here: not a number is bad input (2) before anything is sent.
int param_set(GcsLink& link, const std::string& name, const std::string& value_text,
              double timeout_s);
// Every parameter, in table order; parameters whose value a lossy moment dropped are asked
// for again by index.
int param_list(GcsLink& link, double timeout_s);

}  // namespace apflight::gcs
