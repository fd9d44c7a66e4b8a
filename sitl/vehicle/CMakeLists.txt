# SPDX-License-Identifier: BSD-3-Clause
# The simulated vehicle on the bus: plant + sensors + wind <-> topics.
apflight_library(NAME sitl_vehicle SOURCES sitl_vehicle.cpp
  DEPENDS apflight::plant apflight::sensors apflight::battery apflight::aero apflight::wind apflight::dshot apflight::bus apflight::param)
apflight_test(NAME sitl_vehicle SOURCES test/sitl_vehicle_airframe_test.cpp
  DEPENDS apflight::sitl_vehicle apflight::aero)
