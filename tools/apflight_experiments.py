#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""apflight-experiments: the paper's simulation experiments, reproduced with apflight-sitl.

usage: apflight-experiments {benchmark,wind,wind-circuits,transition,airframes} [--build DIR] [--jobs N] [--runs DIR]
                            [--results DIR] [--emit-jobs FILE | --merge DIR] [experiment options]

  benchmark   circles at --speeds x --airframes x --controllers: RMSE / MaxAE per flight phase and
              the level-flight sideslip; ap-mpc against the hf-mpc upper bound (paper Fig. 5).
  wind        the operational boundary: a straight 12 m/s flight (scenario `line`, heading north)
              under constant longitudinal (north, + = tailwind) x crosswind (east) wind; MaxAE per
              cell, pass at MaxAE <= 1 m, boundary from a logistic-regression classifier.
  wind-circuits  the 12 m/s circle and figure-eight on every airframe in wind of 2 and 4 m/s from 8
              directions, without and with light turbulence: MaxAE, air-relative sideslip, alpha spread
              and the onboard wind estimate's error per flight.
  transition  fast forward / backward transitions (scenario transition_fast) at three
              tangential-acceleration bounds: transition time, height MaxAE, pitch/speed traces.
  airframes   --count tail-sitters drawn with --seed (apflight-airframe generate), each through the
              circles at 8-14 m/s and the 12 m/s figure-eight: pass rate against the targets, pass/fail
              against lift slope and stall angle (tools/airframe_campaign.py).

benchmark, wind and transition fly every run with --turbulence none|light|moderate (default none;
apflight-sitl's Dryden turbulence, MIL-F-8785C, seeded by --seed); wind-circuits sweeps a list.

Every run is an independent apflight-sitl process writing its own metrics.json under --runs
(default out/experiments/<experiment>). --emit-jobs FILE writes the command lines instead of
running them (GNU parallel: `parallel -j 8 < FILE`; Slurm: one line per array task); --merge DIR
then tabulates the directories flown elsewhere. Tables (Markdown), figures (PNG) and a JSON
summary go to --results (default docs/results), each with the command that made it.
"""
import argparse
import json
import math
import os
import re
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import airframe_campaign  # noqa: E402
import provenance as provenance_of  # noqa: E402
import sitl_jobs  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONTROLLERS = ["ap-mpc", "phi-mpc", "hf-mpc", "cascaded-pid"]
COLORS = {"ap-mpc": "tab:red", "phi-mpc": "tab:orange", "hf-mpc": "tab:blue", "cascaded-pid": "tab:green",
          "linear-transition": "tab:gray"}
PHASES = [("forward_transition", "fwd"), ("level", "level"), ("backward_transition", "back")]


def flown_ok(rc, m):
    return rc == 0 and not m.get("crashed", True)


def command_line():
    return provenance_of.command_line("apflight-experiments")


def provenance():
    return f"Command: `{command_line()}`, commit `{provenance_of.source_commit()}`"


def provenance_fields():
    """The command and the commit for a JSON summary (tools/results_tables.py quotes both)."""
    return {"command": command_line(), "commit": provenance_of.source_commit()}


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


# ----------------------------------------------------------------------------------------------
# benchmark

def turbulence_args(a):
    """--turbulence for apflight-sitl (nothing for none: the command lines stay as they were)."""
    return [] if a.turbulence == "none" else ["--turbulence", a.turbulence]


def benchmark_jobs(a):
    return [sitl_jobs.Job(f"{c}/{af}_{v:g}", ["--scenario", "circle", "--speed", f"{v:g}", "--airframe", af,
                                               "--controller", c, "--seed", str(a.seed)] + turbulence_args(a) + a.extra)
            for c in a.controllers for af in a.airframes for v in a.speeds]


def benchmark_report(a, results):
    by = {(j.args[7], j.args[5], float(j.args[3])): (rc, m) for j, rc, m in results}
    lines = [f"# Benchmark: circles, {len(a.airframes)} airframes x {len(a.speeds)} speeds x "
             f"{len(a.controllers)} controllers", "",
             provenance(), "",
             ("No wind" if a.turbulence == "none" else f"No mean wind, {a.turbulence} Dryden turbulence") +
             ", default sensor noise, EKF in the loop, seed %d; errors against the planned trajectory "
             "(m), sideslip in level flight (deg). `CRASH` rows fly until the crash; their errors are not "
             "comparable." % a.seed, "",
             "| airframe | speed m/s | controller | RMSE m | MaxAE m | fwd RMSE/MaxAE | level RMSE/MaxAE | "
             "back RMSE/MaxAE | max sideslip deg | result |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    summary = []
    for af in a.airframes:
        for v in a.speeds:
            for c in a.controllers:
                rc, m = by.get((c, af, v), (1, {"crashed": True, "crash_reason": "not flown"}))
                ph = m.get("phases", {})
                cells = " | ".join(f"{ph.get(k, {}).get('rmse_m', math.nan):.2f} / "
                                   f"{ph.get(k, {}).get('maxae_m', math.nan):.2f}" for k, _ in PHASES)
                ok = flown_ok(rc, m)
                res = "ok" if ok else "CRASH: " + m.get("crash_reason", m.get("failure", "failed"))
                lines.append(f"| {af} | {v:g} | {c} | {m.get('rmse_m', math.nan):.3f} | "
                             f"{m.get('maxae_m', math.nan):.3f} | {cells} | "
                             f"{m.get('max_sideslip_deg', math.nan):.1f} | {res} |")
                summary.append({"airframe": af, "speed_mps": v, "controller": c, "ok": ok,
                                "rmse_m": m.get("rmse_m"), "maxae_m": m.get("maxae_m"),
                                "max_sideslip_deg": m.get("max_sideslip_deg"),
                                "phases": ph, "crash_reason": m.get("crash_reason")})
    # ap-mpc against the upper bound and the other baselines (the issue's targets).
    lines += ["", "## ap-mpc against the baselines", "",
              "ΔRMSE = RMSE(ap-mpc) − RMSE(hf-mpc) (target ≤ 0.2 m); relative ΔMaxAE = MaxAE(ap-mpc) / "
              "MaxAE(hf-mpc) − 1; 'better than' compares whole-flight RMSE (target at 10–14 m/s).", "",
              "| airframe | speed m/s | ΔRMSE m | rel. ΔMaxAE | ≤ 0.2 m | better than cascaded-pid | "
              "better than phi-mpc |", "|---|---|---|---|---|---|---|"]
    s = {(r["controller"], r["airframe"], r["speed_mps"]): r for r in summary}
    for af in a.airframes:
        for v in a.speeds:
            ap, hf = s.get(("ap-mpc", af, v)), s.get(("hf-mpc", af, v))
            if not ap or not hf:
                continue

            def better(other):
                o = s.get((other, af, v))
                if not o:
                    return "—"
                if not ap["ok"]:
                    return "no (ap-mpc crashed)"
                if not o["ok"]:
                    return "yes (it crashed)"
                return "yes" if ap["rmse_m"] < o["rmse_m"] else "**no**"
            if ap["ok"] and hf["ok"]:
                d = ap["rmse_m"] - hf["rmse_m"]
                rel = ap["maxae_m"] / hf["maxae_m"] - 1.0
                lines.append(f"| {af} | {v:g} | {d:+.3f} | {100 * rel:+.0f} % | {'yes' if d <= 0.2 else '**no**'} | "
                             f"{better('cascaded-pid')} | {better('phi-mpc')} |")
            else:
                lines.append(f"| {af} | {v:g} | — | — | {'hf-mpc crashed' if ap['ok'] else '**ap-mpc crashed**'} | "
                             f"{better('cascaded-pid')} | {better('phi-mpc')} |")
    write(os.path.join(a.results, "benchmark.md"), "\n".join(lines) + "\n")
    write(os.path.join(a.results, "benchmark.json"),
          json.dumps({**provenance_fields(), "runs": summary}, indent=1) + "\n")
    benchmark_figure(a, s, os.path.join(a.results, "benchmark.png"))
    print("\n".join(lines))


def benchmark_figure(a, s, path):
    n = len(a.airframes)
    fig, ax = plt.subplots(2, n, figsize=(4.2 * n, 7.5), squeeze=False)
    for i, af in enumerate(a.airframes):
        for c in a.controllers:
            xs = [v for v in a.speeds if s.get((c, af, v), {}).get("ok")]
            ax[0][i].plot(xs, [s[(c, af, v)]["rmse_m"] for v in xs], "o-", color=COLORS.get(c), label=f"{c} RMSE")
            ax[0][i].plot(xs, [s[(c, af, v)]["maxae_m"] for v in xs], "s--", color=COLORS.get(c), alpha=0.6,
                          label=f"{c} MaxAE")
            crashed = [v for v in a.speeds if (c, af, v) in s and not s[(c, af, v)]["ok"]]
            if crashed:
                ax[0][i].plot(crashed, [0.0] * len(crashed), "x", color=COLORS.get(c), ms=10, mew=2)
        ax[0][i].set_title(f"(a) {af}")
        ax[0][i].set_xlabel("speed [m/s]")
        ax[0][i].set_ylabel("position error [m]")
        ax[0][i].set_yscale("log")
        ax[0][i].grid(True, which="both", alpha=0.3)
    ax[0][0].legend(fontsize=7, ncol=2)
    w = 0.8 / max(n, 1)
    for i, af in enumerate(a.airframes):
        d, r, xs = [], [], []
        for j, v in enumerate(a.speeds):
            ap, hf = s.get(("ap-mpc", af, v)), s.get(("hf-mpc", af, v))
            if ap and hf and ap["ok"] and hf["ok"]:
                xs.append(j + (i - (n - 1) / 2) * w)
                d.append(ap["rmse_m"] - hf["rmse_m"])
                r.append(100 * (ap["maxae_m"] / hf["maxae_m"] - 1.0))
        ax[1][0].bar(xs, d, w, label=af)
        if n > 1:
            ax[1][1].bar(xs, r, w, label=af)
    ax[1][0].axhline(0.2, color="k", ls="--", lw=1, label="0.2 m target")
    for k, title in [(0, "(b) RMSE(ap-mpc) − RMSE(hf-mpc) [m]"), (1, "(c) MaxAE(ap-mpc)/MaxAE(hf-mpc) − 1 [%]")]:
        if k < n:
            ax[1][k].set_xticks(range(len(a.speeds)), [f"{v:g} m/s" for v in a.speeds])
            ax[1][k].set_title(title, fontsize=9)
            ax[1][k].grid(True, axis="y", alpha=0.3)
            ax[1][k].legend(fontsize=7)
    if n > 2:
        for c in a.controllers:
            for i, af in enumerate(a.airframes):
                xs = [v for v in a.speeds if s.get((c, af, v), {}).get("ok")]
                ax[1][2].plot(xs, [s[(c, af, v)]["max_sideslip_deg"] for v in xs], ["o-", "s-", "^-"][i % 3],
                              color=COLORS.get(c), label=f"{c} / {af}" if i == 0 else None)
        ax[1][2].set_title("(d) max level-flight sideslip [deg], markers o/s/^ = airframes in (a) order", fontsize=8)
        ax[1][2].set_xlabel("speed [m/s]")
        ax[1][2].set_yscale("log")
        ax[1][2].legend(fontsize=7)
        ax[1][2].grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ----------------------------------------------------------------------------------------------
# wind

def frange(lo, hi, step):
    n = int(round((hi - lo) / step))
    return [round(lo + i * step, 6) for i in range(n + 1)]


def wind_jobs(a):
    return [sitl_jobs.Job(f"{a.controller}_{a.airframe}/lon{lon:+g}_cross{cr:+g}",
                          ["--scenario", "line", "--speed", f"{a.speed:g}", "--airframe", a.airframe,
                           "--controller", a.controller, "--wind", f"{lon:g},{cr:g},0", "--seed", str(a.seed)]
                          + turbulence_args(a) + a.extra)
            for lon in frange(*a.longitudinal) for cr in frange(*a.cross)]


def logistic_fit(X, y, reg=1e-2, iters=50):
    """Logistic regression on quadratic features by Newton's method; returns the weights."""
    F = np.column_stack([np.ones(len(X)), X[:, 0], X[:, 1], X[:, 0] ** 2, X[:, 1] ** 2, X[:, 0] * X[:, 1]])
    w = np.zeros(F.shape[1])
    for _ in range(iters):
        p = 1.0 / (1.0 + np.exp(-F @ w))
        g = F.T @ (p - y) + reg * w
        H = F.T @ (F * (p * (1 - p))[:, None]) + reg * np.eye(len(w))
        w -= np.linalg.solve(H, g)
    return w


def logistic_predict(w, x, y):
    z = w[0] + w[1] * x + w[2] * y + w[3] * x ** 2 + w[4] * y ** 2 + w[5] * x * y
    return 1.0 / (1.0 + np.exp(-z))


def wind_report(a, results):
    rows = []
    for j, rc, m in results:
        lon, cr = (float(x) for x in j.args[j.args.index("--wind") + 1].split(",")[:2])
        ok = flown_ok(rc, m)
        maxae = m.get("maxae_m", math.nan) if ok else math.nan
        # A crash before the mission (no tracking sample): the take-off / hold in that wind failed.
        before = not ok and m.get("phases", {}).get("forward_transition", {}).get("samples", 0) == 0
        rows.append({"longitudinal_mps": lon, "cross_mps": cr, "flown": ok, "maxae_m": maxae,
                     "pass": bool(ok and maxae <= a.threshold), "crash_reason": m.get("crash_reason"),
                     "crashed_before_mission": bool(before)})
    lons, crs = frange(*a.longitudinal), frange(*a.cross)
    cell = {(r["longitudinal_mps"], r["cross_mps"]): r for r in rows}
    lines = [f"# Wind: operational boundary, {a.controller} on {a.airframe}, line at {a.speed:g} m/s", "",
             provenance(), "",
             f"MaxAE (m) per cell; longitudinal wind north (+ tailwind, the line flies north), crosswind east"
             + ("" if a.turbulence == "none" else f", with {a.turbulence} Dryden turbulence") + ". "
             f"Pass: flown and MaxAE ≤ {a.threshold:g} m (**bold**: fail; ✗: crash in the mission; ✗h: crash in "
             f"the take-off or hold before the mission).", "",
             "| cross \\ long. m/s | " + " | ".join(f"{x:+g}" for x in lons) + " |",
             "|---|" + "---|" * len(lons)]
    for cr in reversed(crs):
        cells = []
        for lon in lons:
            r = cell.get((lon, cr))
            if r is None:
                cells.append("—")
            elif not r["flown"]:
                cells.append("✗h" if r["crashed_before_mission"] else "✗")
            else:
                cells.append(f"{r['maxae_m']:.2f}" if r["pass"] else f"**{r['maxae_m']:.2f}**")
        lines.append(f"| {cr:+g} | " + " | ".join(cells) + " |")
    n_pass = sum(r["pass"] for r in rows)
    n_hover = sum(r["crashed_before_mission"] for r in rows)
    lines += ["", f"{n_pass} of {len(rows)} cells pass; {n_hover} crashed before the mission started."]
    X = np.array([[r["longitudinal_mps"], r["cross_mps"]] for r in rows])
    y = np.array([1.0 if r["pass"] else 0.0 for r in rows])
    w = None
    if 0 < n_pass < len(rows):
        w = logistic_fit(X, y)
        acc = np.mean((logistic_predict(w, X[:, 0], X[:, 1]) > 0.5) == (y > 0.5))
        lines.append(f"Boundary: logistic regression on (w_lon, w_cross, w_lon², w_cross², w_lon·w_cross), "
                     f"training accuracy {100 * acc:.0f} %.")
    write(os.path.join(a.results, f"wind_{a.controller}_{a.airframe}.md"), "\n".join(lines) + "\n")
    write(os.path.join(a.results, f"wind_{a.controller}_{a.airframe}.json"),
          json.dumps({**provenance_fields(), "cells": rows,
                      "classifier_weights": None if w is None else list(w)}, indent=1) + "\n")
    fig, ax = plt.subplots(figsize=(6.5, 5.5))
    flown = [r for r in rows if r["flown"]]
    sc = ax.scatter([r["longitudinal_mps"] for r in flown], [r["cross_mps"] for r in flown],
                    c=[min(r["maxae_m"], 3.0) for r in flown], cmap="viridis", s=180, marker="s", vmin=0, vmax=3.0)
    fails = [r for r in rows if not r["pass"]]
    ax.scatter([r["longitudinal_mps"] for r in fails], [r["cross_mps"] for r in fails], marker="x", c="r", s=60,
               label=f"fail (MaxAE > {a.threshold:g} m or crash)")
    if w is not None:
        gx, gy = np.meshgrid(np.linspace(lons[0], lons[-1], 200), np.linspace(crs[0], crs[-1], 200))
        ax.contour(gx, gy, logistic_predict(w, gx, gy), levels=[0.5], colors="k", linestyles="--")
        ax.plot([], [], "k--", label="boundary (logistic regression, p = 0.5)")
    fig.colorbar(sc, label="MaxAE [m] (clipped at 3)")
    ax.set_xlabel("longitudinal wind [m/s] (+ tailwind)")
    ax.set_ylabel("crosswind [m/s] (+ from the left)")
    ax.set_title(f"{a.controller} on {a.airframe}, {a.speed:g} m/s line")
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(os.path.join(a.results, f"wind_{a.controller}_{a.airframe}.png"), dpi=110)
    plt.close(fig)
    print("\n".join(lines))


# ----------------------------------------------------------------------------------------------
# wind, second map: circuits (circle and figure-eight) in wind from 8 directions

CIRCUIT_TARGETS = {2.0: 0.5, 4.0: 1.0}  # MaxAE bound per wind speed [m] (light turbulence: 1.2)
TURBULENT_TARGET_M = 1.2


def circuit_jobs(a):
    jobs = []
    for airframe in a.airframes:
        for scenario in a.scenarios:
            for speed in a.wind_speeds:
                for d in a.directions:
                    for turb in a.turbulence:
                        # Wind blowing FROM d (clockwise from north): the air moves towards d + 180.
                        n = -speed * math.cos(math.radians(d))
                        e = -speed * math.sin(math.radians(d))
                        jobs.append(sitl_jobs.Job(
                            f"{a.controller}_{airframe}/{scenario}_w{speed:g}_from{d:03.0f}_{turb}",
                            ["--scenario", scenario, "--speed", f"{a.speed:g}", "--airframe", airframe,
                             "--controller", a.controller, "--wind", f"{n:.4f},{e:.4f},0",
                             "--turbulence", turb, "--seed", str(a.seed)] + a.extra))
    return jobs


def circuit_row(j, rc, m):
    arg = lambda k: j.args[j.args.index(k) + 1]  # noqa: E731
    n, e = (float(x) for x in arg("--wind").split(",")[:2])
    speed = round(math.hypot(n, e), 3)
    ok = flown_ok(rc, m)
    level = m.get("phases", {}).get("level", {})
    turb = arg("--turbulence")
    bound = TURBULENT_TARGET_M if turb != "none" else CIRCUIT_TARGETS.get(speed, 1.0)
    row = {"airframe": arg("--airframe"), "scenario": arg("--scenario"), "wind_mps": speed,
           "from_deg": round(math.degrees(math.atan2(-e, -n))) % 360, "turbulence": turb, "flown": ok,
           "maxae_m": m.get("maxae_m", math.nan) if ok else math.nan,
           "rmse_m": m.get("rmse_m", math.nan) if ok else math.nan,
           "sideslip_deg": m.get("max_sideslip_deg", math.nan),
           "alpha_std_deg": level.get("alpha_deg", {}).get("std", math.nan),
           "wind_rms_error_mps": m.get("wind_estimate", {}).get("rms_error_mps", math.nan),
           "crash_reason": m.get("crash_reason"), "maxae_bound_m": bound}
    row["pass_maxae"] = bool(ok and row["maxae_m"] <= bound)
    # Sideslip and alpha-spread targets are set for steady wind; with turbulence only MaxAE counts.
    row["pass_air"] = bool(turb != "none" or (row["sideslip_deg"] <= 5.0 and row["alpha_std_deg"] <= 5.0))
    row["pass_wind_estimate"] = bool(turb != "none" or row["wind_rms_error_mps"] <= 0.5)
    return row


def circuit_report(a, results):
    rows = [circuit_row(j, rc, m) for j, rc, m in results]
    lines = [f"# Wind: circuits, {a.controller}, {a.speed:g} m/s circle and figure-eight", "",
             provenance(), "",
             "Wind from 8 directions (clockwise from north, the direction it blows from), constant, without and "
             "with Dryden turbulence (MIL-F-8785C). Per cell: MaxAE [m] / level-flight air-relative sideslip max "
             "[deg] / level-flight alpha std [deg] / wind-estimate RMS error after the first full turn [m/s]. "
             f"Bounds: MaxAE ≤ {CIRCUIT_TARGETS[2.0]:g} m at 2 m/s, ≤ {CIRCUIT_TARGETS[4.0]:g} m at 4 m/s, "
             f"≤ {TURBULENT_TARGET_M:g} m with turbulence; sideslip ≤ 5 deg, alpha std ≤ 5 deg and wind error ≤ "
             "0.5 m/s in steady wind. **bold**: a bound missed; ✗: crash.", ""]
    dirs = sorted(set(r["from_deg"] for r in rows))
    for turb in a.turbulence:
        lines += [f"## Turbulence: {turb}", "",
                  "| airframe | scenario | wind m/s | " + " | ".join(f"from {d}°" for d in dirs) + " |",
                  "|---|---|---|" + "---|" * len(dirs)]
        for airframe in a.airframes:
            for scenario in a.scenarios:
                for speed in a.wind_speeds:
                    cells = []
                    for d in dirs:
                        r = next((r for r in rows if r["airframe"] == airframe and r["scenario"] == scenario and
                                  r["wind_mps"] == speed and r["from_deg"] == d and r["turbulence"] == turb), None)
                        if r is None:
                            cells.append("—")
                        elif not r["flown"]:
                            cells.append("✗")
                        else:
                            txt = (f"{r['maxae_m']:.2f} / {r['sideslip_deg']:.1f} / {r['alpha_std_deg']:.1f} / "
                                   f"{r['wind_rms_error_mps']:.2f}")
                            good = r["pass_maxae"] and r["pass_air"] and r["pass_wind_estimate"]
                            cells.append(txt if good else f"**{txt}**")
                    lines.append(f"| {airframe} | {scenario} | {speed:g} | " + " | ".join(cells) + " |")
        sel = [r for r in rows if r["turbulence"] == turb]
        flown = [r for r in sel if r["flown"]]
        summary = (f"{turb}: {len(flown)} of {len(sel)} flown without a crash; MaxAE within its bound in "
                   f"{sum(r['pass_maxae'] for r in sel)}")
        if turb == "none":
            summary += (f"; sideslip ≤ 5° in {sum(r['sideslip_deg'] <= 5.0 for r in flown)}, alpha std ≤ 5° in "
                        f"{sum(r['alpha_std_deg'] <= 5.0 for r in flown)}, wind estimate within 0.5 m/s in "
                        f"{sum(r['wind_rms_error_mps'] <= 0.5 for r in flown)}")
        lines += ["", summary + ".", ""]
    write(os.path.join(a.results, f"wind_circuits_{a.controller}.md"), "\n".join(lines) + "\n")
    write(os.path.join(a.results, f"wind_circuits_{a.controller}.json"),
          json.dumps({**provenance_fields(), "cells": rows}, indent=1) + "\n")
    fig, axes = plt.subplots(1, len(a.turbulence), figsize=(6 * len(a.turbulence), 4.5), squeeze=False)
    for ax, turb in zip(axes[0], a.turbulence):
        for airframe, marker in zip(a.airframes, "os^"):
            for speed, color in zip(a.wind_speeds, ["tab:blue", "tab:red", "tab:green"]):
                sel = [r for r in rows if r["airframe"] == airframe and r["wind_mps"] == speed and
                       r["turbulence"] == turb and r["flown"]]
                ax.scatter([r["from_deg"] for r in sel], [r["maxae_m"] for r in sel], marker=marker, c=color,
                           label=f"{airframe}, {speed:g} m/s", alpha=0.7)
        for speed, bound in CIRCUIT_TARGETS.items():
            ax.axhline(TURBULENT_TARGET_M if turb != "none" else bound, ls="--", c="gray", lw=0.8)
        ax.set_xlabel("wind from [deg]")
        ax.set_ylabel("MaxAE [m]")
        ax.set_title(f"turbulence: {turb}")
        ax.set_xticks(dirs)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(a.results, f"wind_circuits_{a.controller}.png"), dpi=110)
    plt.close(fig)
    print("\n".join(lines))


# ----------------------------------------------------------------------------------------------
# transition

def transition_scenario(a, level, a_max, a_min):
    with open(os.path.join(SRC, "sitl", "scenarios", "transition_fast.yaml")) as f:
        text = f.read()
    text = re.sub(r"a_max_mps2: *[0-9.]+", f"a_max_mps2: {a_max:g}", text)
    text = re.sub(r"a_min_mps2: *[0-9.]+", f"a_min_mps2: {a_min:g}", text)
    text = text.replace("name: transition_fast", f"name: transition_fast_L{level}")
    path = os.path.join(os.path.abspath(a.runs), "scenarios", f"transition_fast_L{level}.yaml")
    write(path, text)
    return path


def transition_jobs(a):
    jobs = []
    post = [["mkdir", "-p", "{dir}/csv"], ["{bin}/apflight-ulog", "csv", "{dir}/flight_000.ulg", "{dir}/csv"]]
    for i, (amax, amin) in enumerate(a.levels, 1):
        sc = transition_scenario(a, i, amax, amin)
        for c in a.controllers:
            jobs.append(sitl_jobs.Job(f"{c}_L{i}", ["--scenario", sc, "--speed", f"{a.speed:g}", "--airframe",
                                                    a.airframe, "--controller", c, "--seed", str(a.seed)]
                                      + turbulence_args(a) + a.extra, post))
    return jobs


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def transition_traces(d, cruise_mps):
    """Measured transition times, height errors and traces of one flight from its ULog CSVs."""
    g = read_csv(os.path.join(d, "csv", "sim_ground_truth.csv"))
    r = read_csv(os.path.join(d, "csv", "trajectory_reference.csv"))
    mission = r[r["time_s"] >= 0.0]
    if len(mission) < 10:
        return None
    # The mission's reference ends at rest; the vehicle may still be slowing down: 5 s more.
    t0, t1 = mission["t_s"][0], mission["t_s"][-1] + 5.0
    sel = (g["t_s"] >= t0) & (g["t_s"] <= t1)
    t = g["t_s"][sel] - t0
    v = np.sqrt(g["velocity_mps0"][sel] ** 2 + g["velocity_mps1"][sel] ** 2 + g["velocity_mps2"][sel] ** 2)
    qw, qx, qy, qz = (g[f"q{i}"][sel] for i in range(4))
    xb = np.stack([1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy + qw * qz), 2 * (qx * qz - qw * qy)])  # R e_x
    # Pitch of the thrust axis in the vertical plane of the path (heading of the fastest flight):
    # 0 level, 90 deg up, > 90 deg nose back past the vertical (hard deceleration).
    vn, ve = (g[f"velocity_mps{i}"][sel] for i in range(2))
    i_fast = int(np.argmax(vn * vn + ve * ve))
    h = np.array([vn[i_fast], ve[i_fast]]) / max(math.hypot(vn[i_fast], ve[i_fast]), 1e-9)
    pitch = np.degrees(np.arctan2(-xb[2], h[0] * xb[0] + h[1] * xb[1]))
    ref_z = np.interp(g["t_s"][sel], mission["t_s"], mission["position_m2"])
    dh = -(g["position_m2"][sel] - ref_z)  # height error, up positive
    fast = np.nonzero(v >= 0.9 * cruise_mps)[0]
    moving = np.nonzero(v >= 0.5)[0]
    if len(fast) == 0 or len(moving) == 0:
        return {"t": t, "v": v, "pitch": pitch, "dh": dh, "complete": False}
    f_start, f_end = t[moving[0]], t[fast[0]]
    b_start = t[fast[-1]]
    after = np.nonzero((t > b_start) & (v <= 0.5))[0]
    b_end = t[after[0]] if len(after) else math.nan
    fw = (t >= f_start) & (t <= f_end)
    bw = (t >= b_start) & (t <= (b_end if not math.isnan(b_end) else t[-1]))
    # Tangential acceleration flown (speed derivative over a 0.1 s moving average): the level's
    # bound is what the plan keeps; a controller that exceeds it is faster for that reason.
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    k = max(1, int(round(0.1 / dt)))
    a_t = np.gradient(np.convolve(v, np.ones(k) / k, mode="same"), dt)
    return {"t": t, "v": v, "pitch": pitch, "dh": dh, "complete": not math.isnan(b_end),
            "fwd_s": f_end - f_start, "back_s": b_end - b_start, "f_start": f_start, "b_start": b_start,
            "fwd_peak_accel_mps2": float(np.max(a_t[fw])), "back_peak_decel_mps2": float(np.max(-a_t[bw])),
            "fwd_height_maxae_m": float(np.max(np.abs(dh[fw]))), "back_height_maxae_m": float(np.max(np.abs(dh[bw])))}


def transition_report(a, results):
    lines = [f"# Fast transitions on {a.airframe} at {a.speed:g} m/s", "", provenance(), "",
             "Levels: the planner's tangential-acceleration bounds a_max / a_min (m/s²) of scenario "
             "transition_fast. Transition times on the flown speed: forward from 0.5 m/s to 90 % of the "
             "cruise speed, backward from the last 90 % to 0.5 m/s; peak tangential acceleration / deceleration "
             "flown in each (speed derivative, 0.1 s average; the level's bound is a_max / a_min); height MaxAE "
             "against the reference over each transition. Paper field figures: forward 2.0 s / 0.54 m, backward "
             "1.8 s / 0.25 m.", "",
             "| controller | level | a_max / a_min | fwd s | fwd peak a_t m/s² | fwd height MaxAE m | back s | "
             "back peak decel m/s² | back height MaxAE m | whole MaxAE m | result |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    summary, traces = [], {}
    for j, rc, m in results:
        c, lvl = j.name.rsplit("_L", 1)
        lvl = int(lvl)
        amax, amin = a.levels[lvl - 1]
        ok = flown_ok(rc, m)
        tr = None
        try:
            tr = transition_traces(os.path.join(a.runs, j.name), a.speed)
        except (OSError, ValueError, KeyError) as e:
            sys.stderr.write(f"{j.name}: no traces ({e})\n")
        row = {"controller": c, "level": lvl, "a_max": amax, "a_min": amin, "ok": ok,
               "maxae_m": m.get("maxae_m"), "crash_reason": m.get("crash_reason")}
        if tr and tr.get("complete"):
            row.update({k: float(tr[k]) for k in ("fwd_s", "back_s", "fwd_height_maxae_m", "back_height_maxae_m",
                                                   "fwd_peak_accel_mps2", "back_peak_decel_mps2")})
            traces[(c, lvl)] = tr
        summary.append(row)
        res = "ok" if ok else "CRASH: " + str(m.get("crash_reason", m.get("failure", "failed")))
        f = lambda k, fmt: (fmt % row[k]) if k in row else "—"  # noqa: E731
        lines.append(f"| {c} | {lvl} | {amax:g} / {amin:g} | {f('fwd_s', '%.2f')} | {f('fwd_peak_accel_mps2', '%.1f')} | "
                     f"{f('fwd_height_maxae_m', '%.2f')} | {f('back_s', '%.2f')} | {f('back_peak_decel_mps2', '%.1f')} | "
                     f"{f('back_height_maxae_m', '%.2f')} | {m.get('maxae_m', math.nan):.2f} | {res} |")
    write(os.path.join(a.results, f"transition_{a.airframe}.md"), "\n".join(lines) + "\n")
    write(os.path.join(a.results, f"transition_{a.airframe}.json"), json.dumps({**provenance_fields(), "runs": summary},
                                                                 indent=1) + "\n")
    fig, ax = plt.subplots(2, 3, figsize=(13, 7))
    for (c, lvl), tr in sorted(traces.items()):
        style = ["-", "--", ":"][(lvl - 1) % 3]
        for row, start in ((0, tr["f_start"]), (1, tr["b_start"])):
            win = (tr["t"] >= start - 0.5) & (tr["t"] <= start + 4.0)
            tt = tr["t"][win] - start
            lab = f"{c} L{lvl}"
            ax[row][0].plot(tt, tr["pitch"][win], style, color=COLORS.get(c), label=lab)
            ax[row][1].plot(tt, tr["v"][win], style, color=COLORS.get(c), label=lab)
            ax[row][2].plot(tt, tr["dh"][win], style, color=COLORS.get(c), label=lab)
    for row, name in ((0, "forward"), (1, "backward")):
        for k, yl in enumerate(["pitch [deg]", "speed [m/s]", "height error [m]"]):
            ax[row][k].set_title(f"({'abcdef'[3 * row + k]}) {name}: {yl.split(' [')[0]}")
            ax[row][k].set_xlabel("time from transition start [s]")
            ax[row][k].set_ylabel(yl)
            ax[row][k].grid(True, alpha=0.3)
    ax[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(a.results, f"transition_{a.airframe}.png"), dpi=110)
    plt.close(fig)
    print("\n".join(lines))


# ----------------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(prog="apflight-experiments", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="experiment", required=True)

    def common(p):
        p.add_argument("--build", default=os.environ.get("APFLIGHT_BUILD", "build/sitl_default"))
        p.add_argument("--jobs", type=int, default=os.cpu_count() or 2, help="parallel flights")
        p.add_argument("--runs", default=None, help="run directories (default out/experiments/<experiment>)")
        p.add_argument("--results", default=os.path.join(SRC, "docs", "results"))
        p.add_argument("--seed", type=int, default=1)
        p.add_argument("--emit-jobs", metavar="FILE", help="write the command lines, fly nothing")
        p.add_argument("--merge", metavar="DIR", help="tabulate the runs already in DIR, fly nothing")
        p.add_argument("extra", nargs="*", help="extra apflight-sitl arguments (after --)")

    def turbulence(p):
        p.add_argument("--turbulence", default="none", choices=["none", "light", "moderate"],
                       help="apflight-sitl --turbulence of every flight: Dryden, MIL-F-8785C low altitude, "
                            "W20 = 7.7 (light) or 15.4 m/s (moderate), seeded by --seed")

    b = sub.add_parser("benchmark", help="circles: speeds x airframes x controllers")
    common(b)
    turbulence(b)
    b.add_argument("--speeds", nargs="+", type=float, default=[8, 10, 12, 14])
    b.add_argument("--airframes", nargs="+", default=["lyu_global", "ma_bspline", "phi_theory"])
    b.add_argument("--controllers", nargs="+", default=CONTROLLERS)
    w = sub.add_parser("wind", help="longitudinal x crosswind sweep")
    common(w)
    turbulence(w)
    w.add_argument("--longitudinal", nargs=3, type=float, default=[-4, 4, 1], metavar=("MIN", "MAX", "STEP"))
    w.add_argument("--cross", nargs=3, type=float, default=[-4, 4, 1], metavar=("MIN", "MAX", "STEP"))
    w.add_argument("--speed", type=float, default=12.0)
    w.add_argument("--airframe", default="lyu_global")
    w.add_argument("--controller", default="ap-mpc")
    w.add_argument("--threshold", type=float, default=1.0, help="pass: MaxAE <= this [m]")
    c = sub.add_parser("wind-circuits", help="circle and figure-eight in wind from 8 directions")
    common(c)
    c.add_argument("--airframes", nargs="+", default=["lyu_global", "ma_bspline", "phi_theory"])
    c.add_argument("--scenarios", nargs="+", default=["circle", "figure8"])
    c.add_argument("--wind-speeds", nargs="+", type=float, default=[2.0, 4.0])
    c.add_argument("--directions", nargs="+", type=float, default=[0, 45, 90, 135, 180, 225, 270, 315],
                   help="wind from [deg, clockwise from north]")
    c.add_argument("--turbulence", nargs="+", default=["none", "light"], choices=["none", "light", "moderate"])
    c.add_argument("--speed", type=float, default=12.0)
    c.add_argument("--controller", default="ap-mpc")
    t = sub.add_parser("transition", help="fast transitions at three aggressiveness levels")
    common(t)
    turbulence(t)
    t.add_argument("--levels", nargs="+", default=["4:4.5", "6:6.5", "8:8.5"],
                   help="tangential-acceleration bounds a_max:a_min per level [m/s^2]")
    t.add_argument("--speed", type=float, default=12.0)
    t.add_argument("--airframe", default="lyu_global")
    t.add_argument("--controllers", nargs="+", default=["ap-mpc", "linear-transition"])
    for p in (b, w, c, t):
        p.add_argument("--airframe-file", metavar="PATH",
                       help="fly this airframe file (apflight-sitl --airframe-file) instead of the named "
                            "airframes; its vehicle section, if any, is also the firmware's VEH_* belief")
    airframe_campaign.add_parser(sub, common)
    a = ap.parse_args()
    if getattr(a, "airframe_file", None):
        stem = os.path.splitext(os.path.basename(a.airframe_file))[0]
        a.airframes, a.airframe = [stem], stem
    if a.experiment == "transition":
        a.levels = [tuple(float(x) for x in lv.split(":")) for lv in a.levels]
    a.runs = a.merge or a.runs or os.path.join("out", "experiments", a.experiment)
    jobs = {"benchmark": benchmark_jobs, "wind": wind_jobs, "wind-circuits": circuit_jobs,
            "transition": transition_jobs, "airframes": airframe_campaign.jobs}[a.experiment](a)
    if getattr(a, "airframe_file", None):
        for j in jobs:  # after the named airframe's arguments: apflight-sitl flies the file
            j.args += airframe_campaign.file_args(os.path.abspath(a.airframe_file))
    if a.emit_jobs:
        # Absolute paths: the lines may run from another directory or machine (shared file system).
        sitl_jobs.emit_jobs(a.emit_jobs, os.path.abspath(a.build), os.path.abspath(a.runs), jobs)
        print(f"{len(jobs)} jobs -> {a.emit_jobs}; then, with the same options: "
              f"apflight-experiments {a.experiment} --merge {os.path.abspath(a.runs)}")
        return 0
    if a.merge:
        results = sitl_jobs.collect(a.runs, jobs)
    else:
        sys.stderr.write(f"{a.experiment}: {len(jobs)} flights on {a.jobs} processes -> {a.runs}\n")
        t0 = time.monotonic()
        results = sitl_jobs.run_jobs(a.build, a.runs, jobs, a.jobs)
        a.wall_s = time.monotonic() - t0
    if a.experiment == "airframes":
        airframe_campaign.report(a, results, provenance, command_line, write, plt)
        return 0
    {"benchmark": benchmark_report, "wind": wind_report, "wind-circuits": circuit_report,
     "transition": transition_report}[a.experiment](a, results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
