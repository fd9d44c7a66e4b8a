# trajectory message <-> PolyTrajectory glue (not a module: used by modules, SITL and DDS).
apflight_library(NAME trajectory_msg SOURCES trajectory_msg.cpp DEPENDS apflight::trajectory apflight::bus)
