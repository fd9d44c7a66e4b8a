#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# CI: a small airframes campaign run as a cluster would run it. The job list of
# `apflight-experiments airframes --emit-jobs` goes unchanged through GNU parallel, then
# --merge tabulates it; every airframe must have been drawn, loaded and flown (the flight
# targets are measured by the full campaign, not asserted here).
#
#   tools/airframe_campaign_ci.sh BUILD_DIR RUN_DIR [COUNT] [FLIGHT]
set -euo pipefail
build="$(cd "${1:?BUILD_DIR}" && pwd)"
runs="${2:?RUN_DIR}"
count="${3:-2}"
flight="${4:-circle:12}"
rm -rf "$runs"
mkdir -p "$runs"
runs="$(cd "$runs" && pwd)"
exp=("$build/bin/apflight-experiments" airframes --build "$build" --count "$count" --seed 1
     --flights "$flight" --runs "$runs" --results "$runs/results")
"${exp[@]}" --emit-jobs "$runs/jobs.txt"
test "$(wc -l < "$runs/jobs.txt")" -eq "$count"
# A crashed flight exits 1; the merge below reports it.
parallel --will-cite -j 2 --joblog "$runs/parallel.log" < "$runs/jobs.txt" > "$runs/parallel.out" || true
"${exp[@]}" --merge "$runs" > "$runs/report.md"
/usr/bin/python3 - "$runs/results/airframes.json" "$count" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
count = int(sys.argv[2])
assert s["count"] == count, f"{s['count']} airframes tabulated, expected {count}"
for af in s["airframes"]:
    assert len(af["flights"]) == 1, f"{af['name']}: {len(af['flights'])} flights"
    f = af["flights"][0]
    assert f["flown"], f"{af['name']}: not flown: {f['crash_reason']}"
    print(f"{af['name']}: {f['scenario']} {f['speed_mps']:g} m/s RMSE {f['rmse_m']:.3f} m "
          f"MaxAE {f['maxae_m']:.3f} m, {'pass' if f['pass'] else 'misses ' + ', '.join(f['misses'])}")
PY
