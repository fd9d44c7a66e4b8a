#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Flight figures from an apflight SITL run, like the paper's flight figures.

usage: plot_flight.py RUN_DIR        (RUN_DIR holds csv/<topic>.csv from apflight-ulog csv)

Without simulator ground truth (a real flight's log) the state estimate is plotted as flown and
the sideslip figure is left out.

Writes into RUN_DIR:
  top_view.png        reference vs flown path (north-east)
  position_error.png  |p - p_ref| vs time, phases shaded, in-flight hand-overs marked
  speed.png           speed vs time (flown, reference), in-flight hand-overs marked
  attitude.png        pitch of the thrust axis and tilt of the lateral axis (flown, reference)
  sideslip.png        sideslip angle vs time
  wind.png            onboard wind estimate (and the share the models use) vs the plant's wind
  body_rates.png      body rates (flown, MPC command)
  cz.png              online c_z estimate, the learnt slope dc_z/dalpha and the MPC's kappa
  external_moment.png the rate loop's external-moment estimate (aerodynamic moment, RC_DOB_HZ)
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PHASE_COLOURS = {1: ("#fde0c5", "forward transition"), 2: ("#d6ecd2", "level flight"),
                 3: ("#d7e3f4", "backward transition")}


def load(run, topic):
    path = os.path.join(run, "csv", topic + ".csv")
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        return None
    cols = {name: [] for name in rows[0]}
    for r in rows[1:]:
        for name, v in zip(rows[0], r):
            cols[name].append(float(v))
    return cols


def interp(t_src, y_src, t):
    """Linear interpolation without numpy (t_src increasing)."""
    out, j = [], 0
    for x in t:
        while j + 1 < len(t_src) and t_src[j + 1] < x:
            j += 1
        if j + 1 >= len(t_src):
            out.append(y_src[-1])
            continue
        t0, t1 = t_src[j], t_src[j + 1]
        a = 0.0 if t1 == t0 else min(max((x - t0) / (t1 - t0), 0.0), 1.0)
        out.append(y_src[j] * (1 - a) + y_src[j + 1] * a)
    return out


def shade_phases(ax, ref):
    if ref is None:
        return
    t, ph = ref["t_s"], ref["phase"]
    start = 0
    seen = set()
    for i in range(1, len(t) + 1):
        if i == len(t) or ph[i] != ph[start]:
            p = int(ph[start])
            if p in PHASE_COLOURS:
                colour, label = PHASE_COLOURS[p]
                ax.axvspan(t[start], t[i - 1], color=colour, label=None if p in seen else label, zorder=0)
                seen.add(p)
            start = i


def handover_times(run):
    """Times [s] of the accepted in-flight replans (mission_ack.handover_us), for markers."""
    acks = load(run, "mission_ack")
    if acks is None:
        return []
    return [h * 1e-6 for h, r in zip(acks["handover_us"], acks["result"]) if r == 0 and h > 0]


def mark_handovers(ax, times):
    for i, t in enumerate(times):
        ax.axvline(t, color="k", ls=":", lw=1.0, label="hand-over (replan)" if i == 0 else None)


def quat_to_axes(w, x, y, z):
    # columns x_b and y_b of R (body -> world)
    xb = (1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y))
    yb = (2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x))
    return xb, yb


def save(fig, run, name):
    fig.tight_layout()
    fig.savefig(os.path.join(run, name), dpi=110)
    plt.close(fig)


def plot_top_view(run, gt, ref):
    """top_view.png: reference and flown path, north-east."""
    fig, ax = plt.subplots(figsize=(6, 6))
    if ref is not None:
        ax.plot(ref["position_m[1]"], ref["position_m[0]"], "k--", lw=1.2, label="reference")
    ax.plot(gt["position_m[1]"], gt["position_m[0]"], "C0", lw=1.0, label="flown")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend()
    ax.set_title("Top view")
    save(fig, run, "top_view.png")


def plot_position_error(run, gt, ref, handovers):
    """position_error.png: |p - p_ref| over the mission, phases shaded."""
    if ref is None:
        return
    # the mission only (trajectory time >= 0): outside it the MPC holds a point
    keep = [i for i, ts in enumerate(ref["time_s"]) if ts >= 0.0]
    t = [ref["t_s"][i] for i in keep]
    err = []
    for k in range(3):
        pr = [ref[f"position_m[{k}]"][i] for i in keep]
        err.append([a - b for a, b in zip(interp(gt["t_s"], gt[f"position_m[{k}]"], t), pr)])
    norm = [math.sqrt(ex * ex + ey * ey + ez * ez) for ex, ey, ez in zip(*err)]
    fig, ax = plt.subplots(figsize=(9, 4))
    shade_phases(ax, ref)
    mark_handovers(ax, handovers)
    ax.plot(t, norm, "C3", lw=1.0, label="|p - p_ref|")
    for k, name in enumerate("NED"):
        ax.plot(t, err[k], lw=0.7, alpha=0.7, label=f"error {name}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("position error [m]")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("Position error")
    save(fig, run, "position_error.png")


def plot_speed(run, gt, ref, handovers):
    """speed.png: flown and reference speed."""
    speed = [math.sqrt(a * a + b * b + c * c) for a, b, c in
             zip(gt["velocity_mps[0]"], gt["velocity_mps[1]"], gt["velocity_mps[2]"])]
    fig, ax = plt.subplots(figsize=(9, 4))
    shade_phases(ax, ref)
    mark_handovers(ax, handovers)
    ax.plot(gt["t_s"], speed, "C0", label="flown")
    if ref is not None:
        rs = [math.sqrt(a * a + b * b + c * c) for a, b, c in
              zip(ref["velocity_mps[0]"], ref["velocity_mps[1]"], ref["velocity_mps[2]"])]
        ax.plot(ref["t_s"], rs, "k--", lw=1.0, label="reference")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("speed [m/s]")
    ax.legend()
    ax.set_title("Speed")
    save(fig, run, "speed.png")


def plot_attitude(run, gt, ref):
    """attitude.png: thrust-axis pitch and lateral-axis tilt."""
    pitch, tilt = [], []
    for w, x, y, z in zip(gt["q[0]"], gt["q[1]"], gt["q[2]"], gt["q[3]"]):
        xb, yb = quat_to_axes(w, x, y, z)
        pitch.append(math.degrees(math.asin(max(-1.0, min(1.0, -xb[2])))))
        tilt.append(math.degrees(math.asin(max(-1.0, min(1.0, yb[2])))))
    fig, ax = plt.subplots(figsize=(9, 4))
    shade_phases(ax, ref)
    ax.plot(gt["t_s"], pitch, "C0", label="thrust-axis pitch")
    ax.plot(gt["t_s"], tilt, "C1", label="lateral-axis tilt")
    if ref is not None:
        rt = [math.degrees(math.asin(max(-1.0, min(1.0, v)))) for v in ref["lateral_axis[2]"]]
        ax.plot(ref["t_s"], rt, "k--", lw=1.0, label="lateral-axis tilt (reference)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("angle [deg]")
    ax.legend(fontsize=8)
    ax.set_title("Attitude")
    save(fig, run, "attitude.png")


def plot_sideslip(run, truth, ref):
    """sideslip.png: the plant's sideslip (needs the simulator's truth)."""
    if truth is not None:
        fig, ax = plt.subplots(figsize=(9, 4))
        shade_phases(ax, ref)
        beta = [math.degrees(b) if v > 3.0 else float("nan")
                for b, v in zip(truth["beta_rad"], truth["airspeed_mps"])]
        ax.plot(truth["t_s"], beta, "C2")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("sideslip [deg] (airspeed > 3 m/s)")
        ax.set_title("Sideslip")
        save(fig, run, "sideslip.png")


def plot_body_rates(run, gt, ref):
    """body_rates.png: flown body rates and the MPC's command."""
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    cmd = load(run, "mpc_command")
    for k, name in enumerate("xyz"):
        shade_phases(axes[k], ref)
        axes[k].plot(gt["t_s"], gt[f"angular_velocity_radps[{k}]"], "C0", lw=0.8, label="flown")
        if cmd is not None:
            axes[k].plot(cmd["t_s"], cmd[f"angular_velocity_radps[{k}]"], "k--", lw=0.8, label="MPC command")
        axes[k].set_ylabel(f"omega_{name} [rad/s]")
    axes[0].legend(fontsize=8)
    axes[2].set_xlabel("time [s]")
    axes[0].set_title("Body rates")
    save(fig, run, "body_rates.png")


def plot_cz(run, ref):
    """cz.png: the c_z estimate, the learnt slope and the MPC's kappa."""
    cz = load(run, "aero_estimate")
    if cz is not None:
        ms = load(run, "mpc_status")
        have_kappa = ms is not None and "kappa_per_m_rad" in ms
        fig, axes = plt.subplots(2 if have_kappa else 1, 1, figsize=(9, 6.5 if have_kappa else 4),
                                 sharex=True, squeeze=False)
        ax = axes[0][0]
        shade_phases(ax, ref)
        ax.plot(cz["t_s"], cz["c_z"], "C4")
        ax.set_ylabel("c_z [1/m]")
        ax.set_title("Online aerodynamic estimate c_z and the MPC's slope kappa")
        if have_kappa:
            ax = axes[1][0]
            shade_phases(ax, ref)
            if "cz_alpha_slope_per_m_rad" in cz:
                learnt = [(t, k) for t, k, ok in zip(cz["t_s"], cz["cz_alpha_slope_per_m_rad"],
                                                     cz["cz_alpha_slope_valid"]) if ok > 0.5]
                if learnt:
                    ax.plot(*zip(*learnt), ".", ms=1, color="0.6", label="learnt slope dc_z/dalpha")
            ax.plot(ms["t_s"], ms["kappa_per_m_rad"], "C3", label="kappa (MPC)")
            ax.set_ylabel("[1/(m rad)]")
            ax.legend(fontsize=8)
        axes[-1][0].set_xlabel("time [s]")
        save(fig, run, "cz.png")


def plot_wind(run, truth, ref):
    """wind.png: the onboard wind estimate against the plant's wind."""
    we = load(run, "wind_estimate")
    if we is not None:
        fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
        for k, name in enumerate(("north", "east")):
            ax = axes[k]
            shade_phases(ax, ref)
            if truth is not None:
                ax.plot(truth["t_s"], truth[f"wind_mps[{k}]"], color="0.5", lw=0.8, label="plant (truth)")
            ax.plot(we["t_s"], we[f"wind_ned_mps[{k}]"], "C0", label="estimate")
            ax.plot(we["t_s"], we[f"model_wind_ned_mps[{k}]"], "C3--", lw=1, label="used by the models")
            sd = [2.0 * v ** 0.5 for v in we[f"wind_variance_m2ps2[{k}]"]]
            lo = [w - s for w, s in zip(we[f"wind_ned_mps[{k}]"], sd)]
            hi = [w + s for w, s in zip(we[f"wind_ned_mps[{k}]"], sd)]
            ax.fill_between(we["t_s"], [max(x, -10.0) for x in lo], [min(x, 10.0) for x in hi], color="C0",
                            alpha=0.15, lw=0, label="2-sigma")
            ax.set_ylabel(f"wind {name} [m/s]")
        axes[0].legend(fontsize=8, ncol=4)
        axes[0].set_title("Onboard wind estimate")
        axes[1].set_xlabel("time [s]")
        save(fig, run, "wind.png")


def plot_external_moment(run, ref):
    """external_moment.png: the rate loop's external-moment estimate."""
    rs = load(run, "rate_setpoint")
    if rs is not None and "external_moment_nm[0]" in rs:
        fig, ax = plt.subplots(figsize=(9, 4))
        shade_phases(ax, ref)
        for k, name in enumerate("xyz"):
            ax.plot(rs["t_s"], rs[f"external_moment_nm[{k}]"], f"C{k}", lw=0.8, label=f"M_{name}")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("moment [N m] (frame B)")
        ax.set_title("External-moment estimate of the rate loop (held at 0 near the ground)")
        ax.legend(fontsize=8)
        save(fig, run, "external_moment.png")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    run = sys.argv[1]
    truth = load(run, "sim_ground_truth")
    ref = load(run, "trajectory_reference")
    # A real flight has no simulator truth: the state estimate stands in (same field names);
    # the figures that need the truth (sideslip, the plant's wind) are left out.
    gt = truth if truth is not None else load(run, "vehicle_state")
    handovers = handover_times(run)
    if gt is None:
        print(f"plot_flight: neither sim_ground_truth nor vehicle_state in {run}/csv", file=sys.stderr)
        return 1

    plot_top_view(run, gt, ref)
    plot_position_error(run, gt, ref, handovers)
    plot_speed(run, gt, ref, handovers)
    plot_attitude(run, gt, ref)
    plot_sideslip(run, truth, ref)
    plot_body_rates(run, gt, ref)
    plot_cz(run, ref)
    plot_wind(run, truth, ref)
    plot_external_moment(run, ref)
    return 0

if __name__ == "__main__":
    sys.exit(main())
