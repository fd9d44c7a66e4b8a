#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# `make sitl`: the default SITL flight (12 m/s circle on the lyu_global airframe, EKF in the
# loop), with its metrics table, metrics.json, the ULog and the figures in out/sitl.
# Extra arguments go to apflight-sitl, e.g. make sitl SITL_ARGS="--airframe phi_theory --speed 10".
set -euo pipefail
build_dir="${1:?build dir}"
shift
out="${APFLIGHT_SITL_OUT:-out/sitl}"
exec "$build_dir/bin/apflight-sitl" --scenario circle --speed 12 --airframe lyu_global --out "$out" "$@"
