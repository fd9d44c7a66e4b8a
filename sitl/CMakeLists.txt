# SITL: plant, airframes, sensors. Talks to the firmware only through bus topics.
apflight_add_subdirs()
