# SPDX-License-Identifier: BSD-3-Clause
# Command-line programs (apflight-plan, apflight-sitl, apflight-gcs, ...).
apflight_add_subdirs()
