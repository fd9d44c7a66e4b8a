# SPDX-License-Identifier: BSD-3-Clause
# SITL: plant, airframes, sensors. Talks to the firmware only through bus topics.
apflight_add_subdirs()
