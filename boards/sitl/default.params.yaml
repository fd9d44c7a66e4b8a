# SPDX-License-Identifier: BSD-3-Clause
# SITL board parameters (every module.yaml default applies unless set here).
LOG_ENABLE: true
# The simulated world's magnetic field (sitl/sensors MagParams: 0.216, 0.008, 0.428 gauss NED):
# declination atan2(0.008, 0.216), inclination atan2(0.428, |horizontal|). A real vehicle sets
# its site's values.
EKF_MAG_DECL: 0.0370
EKF_MAG_INCL: 1.1032
