# SPDX-License-Identifier: BSD-3-Clause
# apflight-experiments: the paper's experiments (tools/apflight_experiments.py) with this build's
# apflight-sitl as the default.
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/bin/apflight-experiments CONTENT
"#!/bin/sh\nAPFLIGHT_BUILD=\"\${APFLIGHT_BUILD:-${CMAKE_BINARY_DIR}}\" exec /usr/bin/python3 \"${CMAKE_SOURCE_DIR}/tools/apflight_experiments.py\" \"$@\"\n" @ONLY)
file(CHMOD ${CMAKE_BINARY_DIR}/bin/apflight-experiments PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
