#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Flies apflight-sitl (optionally under an emulator) and checks its metrics.json.

usage: check_flight.py OUT_DIR [--max KEY=VALUE ...] -- COMMAND...
Passes when COMMAND exits 0 (flown, not crashed) and every dotted KEY of metrics.json is
<= VALUE; the metrics are printed either way.
"""
import json
import os
import shutil
import subprocess
import sys


def main() -> int:
    args = sys.argv[1:]
    if "--" not in args or not args:
        print(__doc__, file=sys.stderr)
        return 2
    sep = args.index("--")
    out_dir, opts, command = args[0], args[1:sep], args[sep + 1:]
    bounds = []
    for i in range(0, len(opts), 2):
        if opts[i] != "--max" or i + 1 >= len(opts) or "=" not in opts[i + 1]:
            print(f"check_flight: bad option {opts[i:i + 2]}", file=sys.stderr)
            return 2
        key, value = opts[i + 1].split("=", 1)
        bounds.append((key, float(value)))
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)
    proc = subprocess.run(command + ["--out", out_dir], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, check=False)
    print(proc.stdout)
    if proc.returncode != 0:
        print(f"check_flight: exit status {proc.returncode}", file=sys.stderr)
        return 1
    with open(os.path.join(out_dir, "metrics.json"), encoding="utf-8") as f:
        metrics = json.load(f)
    ok = not metrics.get("crashed", True)
    for key, limit in bounds:
        value = metrics
        for part in key.split("."):
            value = value[part]
        good = float(value) <= limit
        print(f"check_flight: {key} = {value} (<= {limit}: {'ok' if good else 'FAIL'})")
        ok = ok and good
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
