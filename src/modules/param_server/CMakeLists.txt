# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME param_server SOURCES param_server_module.cpp param_reply.cpp
  DEPENDS apflight::param apflight::commander)
