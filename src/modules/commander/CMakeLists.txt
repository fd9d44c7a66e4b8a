# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME commander SOURCES commander_module.cpp DEPENDS apflight::commander)
