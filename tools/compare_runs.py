#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Compares two sets of apflight-sitl runs flown from the same arguments (e.g. the same
tools/sitl_grid.py or tools/fault_table.py command on two commits): every run folder (one with a
metrics.json) of BASE must be in NEW with the same metrics, wall-clock measurements aside, and
the same ULog bytes. Exit status 0 if every run is identical, 1 if any differs or is missing,
2 on bad input.

  python3 tools/compare_runs.py out/grid_base out/grid_new
"""
import argparse
import filecmp
import json
import os
import sys

# Measured on the wall clock, so they differ between any two runs of the same flight.
WALL_CLOCK_KEYS = ("wall_s", "realtime_factor", "mpc_solve_us", "plan_ms")


def run_folders(root: str):
    for folder, dirs, files in os.walk(root):
        dirs.sort()
        if "metrics.json" in files:
            yield os.path.relpath(folder, root)


def metrics(path: str) -> dict:
    with open(os.path.join(path, "metrics.json"), encoding="utf-8") as f:
        m = json.load(f)
    for key in WALL_CLOCK_KEYS:
        m.pop(key, None)
    return m


def ulog_verdict(base: str, new: str) -> str:
    logs = sorted(n for n in os.listdir(base) if n.endswith(".ulg"))
    if not logs:
        return "no log"
    for name in logs:
        other = os.path.join(new, name)
        if not os.path.exists(other) or not filecmp.cmp(os.path.join(base, name), other, shallow=False):
            return "DIFFERS"
    return "identical"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base")
    ap.add_argument("new")
    args = ap.parse_args()
    for d in (args.base, args.new):
        if not os.path.isdir(d):
            print(f"compare_runs: {d} is not a folder", file=sys.stderr)
            return 2
    runs = list(run_folders(args.base))
    if not runs:
        print(f"compare_runs: no run (metrics.json) under {args.base}", file=sys.stderr)
        return 2
    differing = 0
    print("| run | metrics | ULog |\n|---|---|---|")
    for run in runs:
        base, new = os.path.join(args.base, run), os.path.join(args.new, run)
        if not os.path.exists(os.path.join(new, "metrics.json")):
            print(f"| {run} | MISSING | MISSING |")
            differing += 1
            continue
        same_metrics = metrics(base) == metrics(new)
        ulog = ulog_verdict(base, new)
        differing += not same_metrics or ulog == "DIFFERS"
        print(f"| {run} | {'identical' if same_metrics else 'DIFFER'} | {ulog} |")
    print(f"\n{len(runs) - differing} of {len(runs)} runs identical")
    return 1 if differing else 0


if __name__ == "__main__":
    sys.exit(main())
