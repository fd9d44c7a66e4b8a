#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""SITL fault campaign: flies apflight-sitl once per fault case, checks each run's verdict
(metrics.json: faults[].as_expected, invariants, crash) and prints the fault table of docs/reliability.md.

  python3 tools/fault_table.py --build build/sitl_default [--jobs 2] [--out out/faults]

Exit status 0 only if every fault was handled as expected, no run crashed and every run kept
its per-cycle invariants -- except the cases listed in KNOWN_FAILURES, which must still fail
(strict: a known failure that passes fails the campaign, so the list cannot go stale). The
campaign runs in `make test` (ctest -R fault_campaign).
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys

FLIGHT = ["--scenario", "circle", "--speed", "12", "--airframe", "lyu_global", "--seed", "1"]

# (faults of one run, what the fault represents)
CASES = [
    (["gnss_outage@8:5"], "GNSS outage 5 s"),
    (["gnss_outage@8:30"], "GNSS outage 30 s"),
    (["gnss_spike@12:50"], "GNSS position spike 50 m"),
    (["gyro_bias@8:2"], "gyro bias jump 2 deg/s (3 axes)"),
    (["accel_bias@8:0.5"], "accelerometer bias jump 0.5 m/s^2 (3 axes)"),
    (["gyro_spike@8:5"], "gyro spike 5 rad/s, one sample"),
    (["motor_eff@8:0.6"], "motor 0 at 60 % efficiency"),
    (["mpc_fail@8:1"], "MPC solver fails 1 cycle"),
    (["mpc_fail@8:5"], "MPC solver fails 5 cycles"),
    (["mpc_fail@8:50"], "MPC solver fails 50 cycles"),
    (["mpc_fail@8:300"], "MPC solver fails 300 cycles (6 s)"),
    (["mpc_overrun@8:1"], "MPC deadline overrun, 1 cycle"),
    (["mpc_overrun@8:5"], "MPC deadline overrun, 5 cycles"),
    (["link_loss@8:5"], "offboard link lost 5 s"),
    (["gust@8:6"], "6 m/s 1-cosine crosswind gust"),
    (["gnss_drift@8:1"], "GNSS position drifting 1 m north over 10 s (multipath)"),
    (["gnss_degrade@8:10"], "GNSS RTK float (0.5 m noise) for 10 s"),
    (["baro_step@8:3"], "barometer step 3 m"),
    (["mag_disturb@8:30"], "heading disturbed 30 deg for 5 s (nearby magnetic field)"),
    (["imu_clip@8:4"], "accelerometer clipping at 4 g under vibration for 5 s"),
    (["gnss_spike@6:50", "gyro_spike@9:5", "gust@12:6", "accel_bias@15:0.3"],
     "four faults in one flight"),
]

# Open failures found by this campaign (case description -> cause). They stay in the table.
# Cases that still fail, each with why (none at present: a hold entered at cruise speed is flown
# by the hover controller until the vehicle has braked; commander, hover_hold_handback_speed_mps).
KNOWN_FAILURES = {}


def run_case(build, out_root, index, faults):
    out = os.path.join(out_root, f"case_{index:02d}")
    cmd = [os.path.join(build, "bin", "apflight-sitl"), *FLIGHT, "--quiet", "--no-plots",
           "--out", out]
    for f in faults:
        cmd += ["--fault", f]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    try:
        with open(os.path.join(out, "metrics.json"), encoding="utf-8") as fh:
            metrics = json.load(fh)
    except (OSError, json.JSONDecodeError):
        metrics = None
    return proc.returncode, metrics, proc.stdout + proc.stderr


def estimator_response(f):
    """The estimator's figure for a sensor fault (what the fault is judged on)."""
    k = f["kind"]
    if k in ("gnss_outage", "gnss_spike", "gnss_drift", "gnss_degrade"):
        return f"position error max {f['max_error_m']:.2f} m"
    if k == "baro_step":
        return (f"height error max {f['max_height_error_m']:.2f} m, "
                f"{f['rejected_samples']} samples rejected")
    if k == "mag_disturb":
        return (f"heading error max {f['max_heading_error_deg']:.1f} deg, "
                f"{f['heading_error_at_watch_end_deg']:.1f} deg 2 s after")
    if k in ("gyro_bias", "accel_bias"):
        return "bias adaptation " + ("on" if f["bias_adapted"] else "**off**")
    if k == "imu_clip":
        flagged = "flagged" if f["clipping_flagged"] else "**not flagged**"
        return f"{f['clipped_samples']} clipped samples, {flagged}"
    return "–"


def describe(f):
    s = f["observed"]
    if "failsafe_reason" in f:
        s += f" ({f['failsafe_reason'].replace('failsafe: ', '')}, +{f['failsafe_after_s']:.2f} s)"
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build/sitl_default")
    ap.add_argument("--out", default="out/faults")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)

    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(lambda ic: run_case(args.build, args.out, ic[0], ic[1][0]),
                                enumerate(CASES)))

    rows = []
    injected = as_expected = crashes = invariant_failures = 0
    unexpected = []
    for (faults, what), (rc, m, output) in zip(CASES, results):
        if m is None:
            print(f"fault_table: {' '.join(faults)}: no metrics (exit {rc})\n{output}",
                  file=sys.stderr)
            crashes += 1
            continue
        crashed = m.get("crashed", True)
        inv_ok = m["invariants"]["ok"]
        crashes += 1 if crashed else 0
        invariant_failures += 0 if inv_ok else 1
        for f in m.get("faults", []):
            injected += 1 if f["injected"] else 0
            as_expected += 1 if f["as_expected"] and rc == 0 else 0
        fs = m.get("faults", [])
        good = all(f["as_expected"] for f in fs) and rc == 0 and inv_ok and not crashed
        if good == (what in KNOWN_FAILURES):
            unexpected.append(what)
        verdict = "yes" if good else "**no**"
        if not good and what in KNOWN_FAILURES:
            verdict += f" (open: {KNOWN_FAILURES[what]})"
        rows.append((
            what,
            "<br>".join(f"`{f['kind']}@{f['at_s']:g}:{f['arg']:g}`" for f in fs),
            "<br>".join(f["expected"] for f in fs),
            "<br>".join(describe(f) for f in fs),
            "<br>".join(estimator_response(f) for f in fs),
            verdict,
            "**yes**" if crashed else "no",
            f"{m['rmse_m']:.2f} / {m['maxae_m']:.2f}",
        ))
        if rc != 0 and what not in KNOWN_FAILURES:
            print(f"fault_table: {' '.join(faults)}: exit {rc}\n{output}", file=sys.stderr)

    print("| fault | injected (`--fault`) | expected | observed (failsafe, after injection) "
          "| estimator | as expected | crashed | RMSE / MaxAE m |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
    print()
    print(f"{injected} faults injected in {len(CASES)} flights, {as_expected} handled as expected, "
          f"{crashes} crashes, {invariant_failures} flights with an invariant violated.")
    for what in unexpected:
        state = "passes: remove it from KNOWN_FAILURES" if what in KNOWN_FAILURES else "failed"
        print(f"fault_table: UNEXPECTED: '{what}' {state}", file=sys.stderr)
    ok = (not unexpected and injected == sum(len(c[0]) for c in CASES)
          and len(results) == len(rows))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
