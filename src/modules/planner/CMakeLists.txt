apflight_module(NAME planner SOURCES planner_module.cpp DEPENDS apflight::mission_planner apflight::trajectory_msg)
