#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Fly a grid of SITL flights and print the accuracy table (Markdown) that README.md and docs/results.md quote.

usage: sitl_grid.py [--build build/sitl_default] [--speeds 8 10 12 14] [--airframes ...]
                    [--scenarios circle figure8@12] [--jobs 2] [--out out/grid] [-- extra apflight-sitl args]

Each run is an independent apflight-sitl process writing its own metrics.json under --out.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sitl_jobs  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build/sitl_default")
    ap.add_argument("--speeds", nargs="+", type=float, default=[8, 10, 12, 14])
    ap.add_argument("--airframes", nargs="+", default=["lyu_global", "ma_bspline", "phi_theory"])
    ap.add_argument("--scenarios", nargs="+", default=["circle", "figure8@12"],
                    help="scenario names; name@speed flies only that speed")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--out", default="out/grid")
    ap.add_argument("--report-only", action="store_true", help="tabulate the metrics already in --out")
    ap.add_argument("extra", nargs="*", help="extra apflight-sitl arguments (after --)")
    a = ap.parse_args()
    jobs = []
    for sc in a.scenarios:
        name, _, fixed = sc.partition("@")
        speeds = [float(fixed)] if fixed else a.speeds
        for v in speeds:
            for af in a.airframes:
                jobs.append((name, v, af))
    sj = [sitl_jobs.Job(f"{sc}_{v:g}_{af}", ["--scenario", sc, "--speed", str(v), "--airframe", af] + a.extra)
          for sc, v, af in jobs]
    if a.report_only:
        flown = sitl_jobs.collect(a.out, sj)
    else:
        flown = sitl_jobs.run_jobs(a.build, a.out, sj, a.jobs)
    results = [(sc, v, af, rc, m) for (sc, v, af), (_, rc, m) in zip(jobs, flown)]
    print("| scenario | speed m/s | airframe | RMSE m | MaxAE m | fwd RMSE/MaxAE | level RMSE/MaxAE | back RMSE/MaxAE "
          "| max sideslip deg | peak m/s | MPC median/p99 us | targets |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    failures = 0
    for sc, v, af, rc, m in results:
        ph = m.get("phases", {})

        def pm(k):
            p = ph.get(k, {})
            return f"{p.get('rmse_m', float('nan')):.2f} / {p.get('maxae_m', float('nan')):.2f}"

        ok = rc == 0 and not m.get("crashed", True)
        mpc = m.get("mpc_solve_us", {})
        # the accuracy targets of the end-to-end issue
        missed = []
        if ok:
            if v <= 12.0 and m.get("rmse_m", 1e9) > 0.35:
                missed.append("RMSE")
            if v <= 12.0 and m.get("maxae_m", 1e9) > 1.0:
                missed.append("MaxAE")
            if v > 12.0 and m.get("rmse_m", 1e9) > 0.5:
                missed.append("RMSE")
            if m.get("max_sideslip_deg", 1e9) > 5.0:
                missed.append("sideslip")
        failures += 0 if ok and not missed else 1
        if not ok:
            result = ("CRASH: " + m.get("crash_reason", "")) if m.get("crashed") else m.get("failure", "failed")
        else:
            result = "pass" if not missed else "miss: " + ", ".join(missed)
        print(f"| {sc} | {v:g} | {af} | {m.get('rmse_m', float('nan')):.3f} | {m.get('maxae_m', float('nan')):.3f} | "
              f"{pm('forward_transition')} | {pm('level')} | {pm('backward_transition')} | "
              f"{m.get('max_sideslip_deg', float('nan')):.1f} | {m.get('peak_speed_mps', float('nan')):.1f} | "
              f"{mpc.get('median', 0):.0f} / {mpc.get('p99', 0):.0f} | {result} |")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
