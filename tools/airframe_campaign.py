# SPDX-License-Identifier: BSD-3-Clause
"""The `airframes` experiment of apflight-experiments: prior-free flight on drawn tail-sitters.

Draws --count airframes of --seed with apflight-airframe (the family of sitl/airframes/README.md)
and flies each through --flights (default: circles at 8, 10, 12, 14 m/s and the 12 m/s
figure-eight) with one parameter set: the board's defaults, the firmware told the vehicle's
mass, inertia and motors (VEH_*, from the airframe file; --mass-belief scales VEH_MASS to study
a wrong belief). A flight passes when flown without a crash with RMSE <= 0.35 m (0.5 m at 14 m/s
and above), MaxAE <= 1.0 m, level-flight sideslip <= 5 deg and level-flight alpha std <= 5 deg;
an airframe passes when all its flights do.
"""
import json
import math
import os
import subprocess
import sys

import yaml

import sitl_jobs

DEFAULT_FLIGHTS = ["circle:8", "circle:10", "circle:12", "circle:14", "figure8:12"]
# Firmware belief from the airframe file's vehicle section.
VEH_FROM_FILE = [("VEH_MASS", "mass_kg"), ("VEH_ARM_Y", "motor_arm_y_m"), ("VEH_ARM_Z", "motor_arm_z_m"),
                 ("VEH_CM", "motor_torque_coefficient_m"), ("VEH_MOT_MAX_N", "motor_max_thrust_n"),
                 ("VEH_MOT_QUAD_K", "motor_quadratic_k"), ("VEH_MOT_TAU", "motor_time_constant_s")]


def add_parser(sub, common):
    p = sub.add_parser("airframes", help="drawn tail-sitters: every airframe through the flights")
    common(p)
    p.add_argument("--count", type=int, default=100, help="airframes drawn (indices 0 .. count-1)")
    p.add_argument("--flights", nargs="+", default=DEFAULT_FLIGHTS, metavar="SCENARIO:SPEED")
    p.add_argument("--mass-belief", type=float, default=1.0,
                   help="VEH_MASS = this x the true mass (1.15: the firmware believes 15 %% more)")
    return p


def family_dir(a):
    return os.path.join(os.path.abspath(a.runs), "airframes")


def draw(a):
    """The airframe files (drawn unless merging) and their drawn parameters."""
    out = family_dir(a)
    if not a.merge:
        cmd = [os.path.join(a.build, "bin", "apflight-airframe"), "generate", "--seed", str(a.seed),
               "--count", str(a.count), "--out", out]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"apflight-experiments: {' '.join(cmd)} failed:\n{p.stderr}")
    with open(os.path.join(out, "family.json")) as f:
        return json.load(f)[:a.count]


def file_args(path):
    """apflight-sitl arguments flying an airframe file, the firmware told its vehicle if it has one."""
    return ["--airframe-file", path] + vehicle_params(path, 1.0)


def vehicle_params(path, mass_belief):
    """--param VEH_*=... from the file's vehicle section (none without one)."""
    with open(path) as f:
        text = f.read()
    doc = json.loads(text) if path.endswith(".json") else yaml.safe_load(text)
    v = doc.get("vehicle") if isinstance(doc, dict) else None
    if not v:
        return []
    params = [(name, v[key]) for name, key in VEH_FROM_FILE]
    params[0] = ("VEH_MASS", v["mass_kg"] * mass_belief)
    params += [(f"VEH_I{axis}", v["inertia_kgm2"][i]) for i, axis in enumerate(["XX", "YY", "ZZ"])]
    return [x for name, value in params for x in ("--param", f"{name}={value:.9g}")]


def parse_flight(spec):
    scenario, speed = spec.split(":")
    return scenario, float(speed)


def jobs(a):
    a.family = draw(a)
    out = []
    for af in a.family:
        path = os.path.join(family_dir(a), af["file"])
        name = os.path.splitext(af["file"])[0]
        for spec in a.flights:
            scenario, speed = parse_flight(spec)
            out.append(sitl_jobs.Job(f"{name}/{scenario}_{speed:g}",
                                     ["--scenario", scenario, "--speed", f"{speed:g}", "--airframe-file", path,
                                      "--seed", str(a.seed)] + vehicle_params(path, a.mass_belief) + a.extra))
    return out


def flight_row(job, rc, m):
    """One flight against the issue's bounds. Taken from metrics.json alone (a flight run here and one
    merged from elsewhere tabulate the same): crashed, an unfinished mission ("failure"), and apart from
    the bounds the stack's invariants (e.g. a motor demand DShot had to clamp), which make apflight-sitl
    exit 1 but are not among the issue's bounds."""
    arg = lambda k: job.args[job.args.index(k) + 1]  # noqa: E731
    speed = float(arg("--speed"))
    ok = not m.get("crashed", True) and "failure" not in m
    level = m.get("phases", {}).get("level", {})
    inv = m.get("invariants", {})
    row = {"airframe": job.name.split("/")[0], "scenario": arg("--scenario"), "speed_mps": speed, "flown": ok,
           "exit_status": rc, "rmse_m": m.get("rmse_m", math.nan), "maxae_m": m.get("maxae_m", math.nan),
           "sideslip_deg": m.get("max_sideslip_deg", math.nan),
           "alpha_std_deg": level.get("alpha_deg", {}).get("std", math.nan),
           "crash_reason": m.get("crash_reason", m.get("failure")) if not ok else None,
           "invariants_ok": bool(inv.get("ok", False)), "dshot_clamped": inv.get("dshot_clamped", 0)}
    rmse_bound = 0.5 if speed >= 14 else 0.35
    misses = []
    if not ok:
        misses.append("crash" if m.get("crashed", True) else "failed")
    else:
        if not row["rmse_m"] <= rmse_bound:
            misses.append("rmse")
        if not row["maxae_m"] <= 1.0:
            misses.append("maxae")
        if not row["sideslip_deg"] <= 5.0:
            misses.append("sideslip")
        if not row["alpha_std_deg"] <= 5.0:
            misses.append("alpha")
    row["misses"] = misses
    row["pass"] = not misses
    return row


# Drawn parameters compared between passing and failing airframes (the file's generated, vehicle and
# sideslip sections).
FAILURE_PARAMETERS = [("generated", "lift_slope_per_rad"), ("generated", "stall_angle_deg"),
                      ("generated", "stall_sharpness_per_rad"), ("generated", "aspect_ratio"),
                      ("generated", "pitch_moment_fraction"), ("generated", "wing_loading_n_per_m2"),
                      ("generated", "thrust_to_weight"), ("vehicle", "mass_kg"), ("vehicle", "wing_span_m"),
                      ("vehicle", "motor_arm_y_m"), ("vehicle", "motor_torque_coefficient_m"),
                      ("sideslip", "side_force_slope_per_rad"), ("sideslip", "yaw_moment_slope_per_rad"),
                      ("sideslip", "roll_centre_shift")]


def failure_modes(a, airframes, rows):
    """Misses by kind and the drawn parameters of passing against failing airframes."""
    lines = ["## Failure modes", "", "| bound missed | flights |", "|---|---|"]
    for kind in ["crash", "failed", "rmse", "maxae", "sideslip", "alpha"]:
        lines.append(f"| {kind} | {sum(kind in r['misses'] for r in rows)} of {len(rows)} |")
    lines.append(f"| (not a bound) an invariant violated, e.g. a motor demand clamped | "
                 f"{sum(not r['invariants_ok'] for r in rows)} of {len(rows)} |")
    docs = {}
    for x in airframes:
        with open(os.path.join(family_dir(a), x["file"])) as f:
            docs[x["name"]] = yaml.safe_load(f)
    ok = [x for x in airframes if x["passed"]]
    bad = [x for x in airframes if not x["passed"]]
    lines += ["", f"Drawn parameters, median (min .. max), of the {len(ok)} passing and {len(bad)} failing airframes:",
              "", "| parameter | passing | failing |", "|---|---|---|"]

    def stat(sel, section, key):
        v = sorted(docs[x["name"]][section][key] for x in sel)
        return f"{v[len(v) // 2]:.3g} ({v[0]:.3g} .. {v[-1]:.3g})" if v else "—"
    for section, key in FAILURE_PARAMETERS:
        lines.append(f"| {key} | {stat(ok, section, key)} | {stat(bad, section, key)} |")
    return lines + [""]


def report(a, results, provenance, command_line, write, plt):
    rows = [flight_row(j, rc, m) for j, rc, m in results]
    by_af = {}
    for r in rows:
        by_af.setdefault(r["airframe"], []).append(r)
    airframes = []
    for af in a.family:
        name = os.path.splitext(af["file"])[0]
        fl = by_af.get(name, [])
        airframes.append(dict(af, name=name, flights=fl, passed=bool(fl) and all(r["pass"] for r in fl),
                              crashed=any(not r["flown"] for r in fl),
                              invariants_ok=all(r["invariants_ok"] for r in fl)))
    n = len(airframes)
    passed = sum(x["passed"] for x in airframes)
    crashed = sum(x["crashed"] for x in airframes)
    strict = sum(x["passed"] and x["invariants_ok"] for x in airframes)
    wall = getattr(a, "wall_s", None)
    lines = [f"# Airframes: {n} drawn tail-sitters (seed {a.seed}) x {len(a.flights)} flights", "",
             provenance(), "",
             "ap-mpc, EKF, default sensors, still air, one parameter set (the board's defaults; VEH_* told the "
             f"vehicle's mass{'' if a.mass_belief == 1.0 else f' x {a.mass_belief:g}'}, inertia and motors). "
             "Pass: flown, RMSE ≤ 0.35 m (≤ 0.5 m at 14 m/s), MaxAE ≤ 1.0 m, level-flight sideslip ≤ 5°, "
             "level-flight alpha std ≤ 5°, in every flight. Cells: RMSE / MaxAE m / max sideslip ° / alpha std °; "
             "**bold** misses a bound, ✗ crashed; (clamp N): the flight violated an invariant of the stack, N motor "
             "demands clamped by DShot (apflight-sitl exits 1; not one of the issue's bounds).", "",
             f"**{passed} of {n} airframes pass ({100.0 * passed / max(n, 1):.0f} %); {crashed} crashed in at least one "
             f"flight; {strict} pass with no invariant of the stack violated either.**" + (f" Wall time {wall:.0f} s for {len(rows)} flights on {a.jobs} processes." if wall else ""),
             "", "| airframe | a_L /rad | stall ° | sharp. /rad | Cm frac. | mass kg | T/W | " +
             " | ".join(a.flights) + " | result |", "|---|---|---|---|---|---|---|" + "---|" * len(a.flights) + "---|"]
    for x in airframes:
        cells = []
        for spec in a.flights:
            scenario, speed = parse_flight(spec)
            r = next((r for r in x["flights"] if r["scenario"] == scenario and r["speed_mps"] == speed), None)
            if r is None:
                cells.append("—")
            elif not r["flown"]:
                cells.append("✗")
            elif not r["invariants_ok"]:
                txt = f"{r['rmse_m']:.2f} / {r['maxae_m']:.2f} / {r['sideslip_deg']:.1f} / {r['alpha_std_deg']:.1f}"
                cells.append((txt if r["pass"] else f"**{txt}**") + f" (clamp {r['dshot_clamped']})")
            else:
                txt = f"{r['rmse_m']:.2f} / {r['maxae_m']:.2f} / {r['sideslip_deg']:.1f} / {r['alpha_std_deg']:.1f}"
                cells.append(txt if r["pass"] else f"**{txt}**")
        misses = sorted({m for r in x["flights"] for m in r["misses"]})
        lines.append(f"| {x['name']} | {x['lift_slope_per_rad']:.2f} | {x['stall_angle_deg']:.1f} | "
                     f"{x['stall_sharpness_per_rad']:.0f} | {x['pitch_moment_fraction']:.2f} | {x['mass_kg']:.2f} | "
                     f"{x['thrust_to_weight']:.2f} | " + " | ".join(cells) +
                     f" | {'pass' if x['passed'] else 'fail: ' + ', '.join(misses)} |")
    per_flight = []
    for spec in a.flights:
        scenario, speed = parse_flight(spec)
        sel = [r for r in rows if r["scenario"] == scenario and r["speed_mps"] == speed]
        per_flight.append(f"{spec} {sum(r['pass'] for r in sel)}/{len(sel)}")
    lines += ["", "Flights passed: " + ", ".join(per_flight) + ".", ""] + failure_modes(a, airframes, rows)
    tag = "" if a.mass_belief == 1.0 else f"_mass{a.mass_belief:g}"
    write(os.path.join(a.results, f"airframes{tag}.md"), "\n".join(lines) + "\n")
    write(os.path.join(a.results, f"airframes{tag}.json"),
          json.dumps({"command": command_line(), "wall_s": wall, "passed": passed, "passed_invariants_ok": strict, "count": n,
                      "airframes": airframes}, indent=1) + "\n")
    figure(airframes, os.path.join(a.results, f"airframes{tag}.png"), plt)
    print("\n".join(lines))


def figure(airframes, path, plt):
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    for x in airframes:
        style = ("o", "tab:green") if x["passed"] else (("x", "black") if x["crashed"] else ("s", "tab:red"))
        ax[0].scatter(x["lift_slope_per_rad"], x["stall_angle_deg"], marker=style[0], c=style[1])
        ax[1].scatter(x["wing_span_m"], x["thrust_to_weight"], marker=style[0], c=style[1])
    for a, (xl, yl) in zip(ax, [("lift slope a_L [1/rad]", "stall angle [deg]"),
                                ("wing span [m]", "thrust / weight")]):
        a.set_xlabel(xl)
        a.set_ylabel(yl)
        a.grid(True, alpha=0.3)
    ax[0].set_title("green o: pass, red square: a bound missed, black x: crash")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
