# SPDX-License-Identifier: BSD-3-Clause
# Campaigns: GNU parallel runs the job lists of apflight-experiments --emit-jobs (the CI's small
# airframes campaign, tools/airframe_campaign_ci.sh). Sourced by tools/setup.sh.
install_packages parallel
