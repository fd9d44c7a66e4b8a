#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# `make sitl`: the default SITL flight (12 m/s circle on the lyu_global airframe, EKF in the
# loop), with its metrics table, metrics.json, the ULog and the figures in out/sitl.
# Extra arguments go to apflight-sitl, e.g. make sitl SITL_ARGS="--airframe phi_theory --speed 10".
set -euo pipefail
build_dir="${1:?build dir}"
shift
out="${APFLIGHT_SITL_OUT:-out/sitl}"
# The defaults, each unless the extra arguments set it (apflight-sitl takes an option once).
defaults=()
has() { local o; for o in "${@:2}"; do [[ "$o" == "$1" || "$o" == "$1="* ]] && return 0; done; return 1; }
has --scenario "$@" || has --trajectory "$@" || defaults+=(--scenario circle)
has --speed "$@" || defaults+=(--speed 12)
has --airframe "$@" || has --airframe-file "$@" || defaults+=(--airframe lyu_global)
has --out "$@" || defaults+=(--out "$out")
exec "$build_dir/bin/apflight-sitl" "${defaults[@]}" "$@"
