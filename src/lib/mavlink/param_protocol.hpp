// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The MAVLink PARAM protocol's view of the parameter table: PARAM_VALUE of a parameter, names
// in the 16-byte param_id field, and the value of a PARAM_SET. Integer parameters travel
// bytewise in the float field (MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE, as PX4 and
// QGroundControl do): the int32's bits, not its value converted to float.
#include <cstdint>
#include <string>

#include "apflight/mavlink/messages.hpp"
#include "param/param.hpp"

namespace apflight::mavlink {

ParamValue param_value(param::Id id);
// The parameter named by a param_id field (NUL-terminated, or all 16 bytes used), if any.
bool find_param(const char (&param_id)[16], param::Id* id);
// The numeric value a PARAM_SET carries for this parameter; false (and *error) if its
// param_type does not match the parameter's type.
bool value_of_set(const ParamSet& m, const param::Def& d, double* value, std::string* error);

}  // namespace apflight::mavlink
