# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME dshot_output SOURCES dshot_output_module.cpp DEPENDS apflight::dshot apflight::vehicle_params)
