#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""A HITL flight on one machine: apflight-sitl --hitl on a pty it creates (or on UDP with
--udp), the board (apflight --hitl) on the other end, the simulator's operator on the same link.

  tools/hitl_flight.py --bin build/sitl_default/bin --out out/hitl -- --scenario hover

Writes OUT/metrics.json (the simulator's: tracking, link statistics), OUT/board.log (the board's
output, its module status lines), OUT/board_work_queues.json (its work-queue table),
OUT/hitl_summary.json (the targets' figures; prints them) and, unless --no-plots, the flight
figures of the board's own log in OUT/board (as tools/plot_flight.py draws a lockstep flight's,
without the simulator's truth, which the board does not have). --compare-lockstep also flies the
same flight in lockstep (OUT/lockstep) and prints the targets: tracking RMSE within 1.5x of
lockstep's, the board's 400 Hz rate_ctrl deadline misses <= 0.1 %, link load <= 70 % of the baud
rate. The --expect-* options turn it into a test of behaviour: exit status 1 if an expectation
fails (the targets are printed, never asserted). Bounded: every wait has a time limit.

  tools/hitl_flight.py --bin build/sitl_default/bin --out out/hitl_circle --dds-domain 57 \
      --compare-lockstep -- --scenario circle --speed 10
"""
import argparse
import glob
import json
import os
import re
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import time

MAVLINK_LINE = re.compile(r"mavlink: UDP \w+, serial \w+, HITL link (\w+), (\d+) frames in")
HITL_LINE = re.compile(
    r"hitl: (\d+) frames in, (\d+) out, (\d+) bad checksum, (\d+) samples rejected; IMU stream "
    r"(.+?), (\d+) gaps > [\d.]+ ms \(longest ([\d.]+) ms\), (\d+) losses > [\d.]+ ms; (\d+) motor "
    r"commands withheld, (\d+) send failures, (\d+) MAVLink frames lost to a full queue")


def free_udp_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_file(path, proc, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if os.path.exists(path) and os.path.getsize(path) > 0:
            return open(path).read().strip()
        if proc.poll() is not None:
            return None
        time.sleep(0.05)
    return None


def stop(proc, timeout_s=15):
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
    try:
        return proc.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        return proc.wait()


def board_status(log_text):
    m = HITL_LINE.search(log_text)
    if not m:
        return None
    keys = ["frames_in", "frames_out", "bad_checksum", "samples_rejected", "stream_state", "gaps",
            "longest_gap_ms", "losses", "commands_withheld", "send_failures", "mavlink_frames_lost"]
    values = list(m.groups())
    out = {}
    for k, v in zip(keys, values):
        out[k] = v if k == "stream_state" else float(v) if k == "longest_gap_ms" else int(v)
    return out


def mavlink_on_link(log_text):
    """The board's MAVLink module on the HITL link: the frames it took from there (None: off)."""
    m = MAVLINK_LINE.search(log_text)
    return int(m.group(2)) if m and m.group(1) == "on" else None


def queue_row(rows, item):
    return next((r for r in rows if r["item"] == item), None)


def summarize(out, sim_rc, board_rc):
    metrics = json.load(open(os.path.join(out, "metrics.json")))
    board_log = open(os.path.join(out, "board.log")).read()
    rows_path = os.path.join(out, "board_work_queues.json")
    rows = json.load(open(rows_path)) if os.path.exists(rows_path) else []
    rate = queue_row(rows, "rate_control") or {}
    runs = rate.get("runs", 0)
    summary = {
        "flight": metrics.get("flight"),
        "sim_exit": sim_rc,
        "board_exit": board_rc,
        "flown": metrics.get("ok", False),
        "rmse_m": metrics.get("rmse_m"),
        "maxae_m": metrics.get("maxae_m"),
        "phases": {k: v.get("rmse_m") for k, v in metrics.get("phases", {}).items()},
        "link_load": metrics["link"].get("load"),
        "baud": metrics["link"].get("baud"),
        "round_trip_us": metrics["link"]["round_trip_us"],
        "commands_stale": metrics["link"]["from_board"]["stale"],
        "commands_rejected": metrics["link"]["from_board"]["rejected"],
        "bad_checksum_sim": metrics["link"]["from_board"]["bad_checksum"],
        "rate_ctrl_runs": runs,
        "rate_ctrl_deadline_misses": rate.get("deadline_misses"),
        "rate_ctrl_miss_fraction": rate.get("deadline_misses", 0) / runs if runs else None,
        "board": board_status(board_log),
        "board_mavlink_on_hitl_link": mavlink_on_link(board_log),
        "operator": metrics.get("operator", {}),
        "mission": metrics.get("mission"),
        "failure": metrics.get("failure"),
    }
    json.dump(summary, open(os.path.join(out, "hitl_summary.json"), "w"), indent=2)
    return summary


def board_figures(args):
    """The flight figures from the board's log: its ULog as CSV, then tools/plot_flight.py."""
    board_dir = os.path.join(args.out, "board")
    logs = sorted(glob.glob(os.path.join(board_dir, "*.ulg")))
    if not logs:
        return []
    python = os.environ.get("APFLIGHT_PYTHON", sys.executable)
    plot = os.path.join(os.path.dirname(os.path.abspath(__file__)), "plot_flight.py")
    for cmd in ([os.path.join(args.bin, "apflight-ulog"), "csv", logs[-1],
                 os.path.join(board_dir, "csv")],
                [python, plot, board_dir]):
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           timeout=120)
        if r.returncode != 0:
            print(f"hitl_flight: figures: {' '.join(cmd)} failed:\n{r.stdout}")
            return []
    return sorted(os.path.basename(f) for f in glob.glob(os.path.join(board_dir, "*.png")))


def hold_time_s(operator):
    return next((e["t_s"] for e in operator.get("events", []) if e["event"] == "hold"), None)


def board_land_time_s(operator):
    return next((e["t_s"] for e in operator.get("events", []) if e["event"] == "land"), None)


def check(summary, args):
    failures = []

    def expect(cond, what):
        print(f"{'ok  ' if cond else 'FAIL'} {what}")
        if not cond:
            failures.append(what)

    board = summary["board"] or {}
    expect(summary["sim_exit"] == 0 and summary["flown"], "flown, landed and disarmed")
    expect(summary["board_exit"] == 0, "the board stopped cleanly")
    expect(summary["board"] is not None, "the board reported its HITL link")
    expect(board.get("mavlink_frames_lost", 1) == 0,
           "no MAVLink frame lost between the link's driver and the MAVLink module")
    expect(summary["commands_rejected"] == 0, "every motor command a DShot value (no NaN)")
    expect(summary["commands_stale"] == 0, "no motor command computed from stale samples")
    if summary["flight"] == "mission":
        m = summary["mission"] or {}
        points = len(m.get("waypoints", []))
        reached = summary["operator"].get("mission_items_reached", [])
        expect(points > 0 and len(reached) == points,
               f"the board reported every waypoint reached ({len(reached)} of {points})")
        expect(points > 0 and m.get("within_corridor") == points,
               f"the vehicle passed every waypoint within its box and 1 m "
               f"({m.get('within_corridor')} of {points})")
    if summary["flight"] in ("hover", "mission"):
        heard = summary["board_mavlink_on_hitl_link"]
        expect(heard is not None and heard > 0,
               f"the operator flew it over the HITL link ({heard} frames to the board's MAVLink)")
    if not args.no_plots:
        figures = summary.get("figures", [])
        expect("top_view.png" in figures and "attitude.png" in figures,
               f"the flight figures from the board's log ({len(figures)} in board/)")
    if args.expect_gaps is not None:
        expect(board.get("gaps", 0) >= args.expect_gaps,
               f"the board flagged >= {args.expect_gaps} gaps ({board.get('gaps')})")
    if args.expect_losses is not None:
        expect(board.get("losses", 0) >= args.expect_losses,
               f"the board declared >= {args.expect_losses} stream losses ({board.get('losses')})")
    if args.expect_board_land_after is not None:
        op = summary["operator"]
        hold, land = hold_time_s(op), board_land_time_s(op)
        after = land - hold if hold is not None and land is not None else None
        lo, hi = args.expect_board_land_after
        expect(op.get("board_landed_itself") and after is not None and lo <= after <= hi,
               f"the board landed by itself {lo}-{hi} s after the hold began ({after})")
    return failures


def print_targets(args, sitl_args, summary):
    lock_out = os.path.join(args.out, "lockstep")
    lock_args = []
    skip = False
    for a in sitl_args:  # the HITL-only options stay out of the lockstep flight
        if skip:
            skip = False
            continue
        if a == "--hitl-gap":
            skip = True
            continue
        lock_args.append(a)
    subprocess.run([os.path.join(args.bin, "apflight-sitl"), "--out", lock_out, "--quiet",
                    "--no-plots"] + lock_args, stdout=subprocess.DEVNULL, timeout=args.timeout)
    lock = json.load(open(os.path.join(lock_out, "metrics.json")))
    ratio = summary["rmse_m"] / lock["rmse_m"] if lock.get("rmse_m") else None
    frac = summary["rate_ctrl_miss_fraction"]
    load = summary["link_load"]
    rows = [("tracking RMSE / lockstep's", ratio, 1.5, f"{summary['rmse_m']:.3f} m / {lock['rmse_m']:.3f} m"),
            ("rate_ctrl deadline misses [%]", 100.0 * frac if frac is not None else None, 0.1,
             f"{summary['rate_ctrl_deadline_misses']} of {summary['rate_ctrl_runs']}"),
            ("link load [% of baud]", 100.0 * load if load is not None else None, 70.0,
             f"{summary['baud']} baud")]
    print(f"{'target':32s} {'measured':>10s} {'bound':>7s}  verdict")
    for name, value, bound, detail in rows:
        met = value is not None and value <= bound
        shown = f"{value:10.3f}" if value is not None else f"{'n/a':>10s}"
        print(f"{name:32s} {shown} {bound:7.2f}  {'met' if met else 'NOT MET'} ({detail})")
    summary["targets"] = {"rmse_ratio": ratio, "lockstep_rmse_m": lock.get("rmse_m"),
                          "rate_ctrl_miss_percent": 100.0 * frac if frac is not None else None,
                          "link_load_percent": 100.0 * load if load is not None else None}
    json.dump(summary, open(os.path.join(args.out, "hitl_summary.json"), "w"), indent=2)


def fly_once(args, sitl_args):
    dds = ["DDS_EN=0"] if args.dds_domain is None else ["DDS_EN=1", f"DDS_DOMAIN={args.dds_domain}"]
    for f in ("hitl_device", "metrics.json", "board_work_queues.json"):
        if os.path.exists(os.path.join(args.out, f)):
            os.remove(os.path.join(args.out, f))
    port = free_udp_port()
    sim_link, board_link = "pty", None
    if args.udp:
        hitl_port = free_udp_port()
        sim_link = board_link = f"udp:127.0.0.1:{hitl_port}"
    # The board's own MAVLink UDP port (for a ground station beside the operator) is a free one,
    # so that flights in parallel do not share it.
    sim_cmd = [os.path.join(args.bin, "apflight-sitl"), "--hitl", sim_link, "--out", args.out,
               "--quiet", "--no-plots"] + sitl_args
    sim_log = open(os.path.join(args.out, "sim.log"), "w")
    sim = subprocess.Popen(sim_cmd, stdout=sim_log, stderr=subprocess.STDOUT)
    device = board_link or wait_for_file(os.path.join(args.out, "hitl_device"), sim, 20.0)
    if device is None:
        stop(sim)
        print(open(os.path.join(args.out, "sim.log")).read())
        sys.exit("hitl_flight: the simulator made no pty")
    board_cmd = shlex.split(args.board_emulator) + [
                 os.path.join(args.board_bin or args.bin, "apflight"), "--hitl", device,
                 "--log-dir", os.path.join(args.out, "board"), "--param", f"MAV_UDP_PORT={port}",
                 "--status-json", os.path.join(args.out, "board_work_queues.json")]
    for kv in dds + args.board_param:
        board_cmd += ["--param", kv]
    if not args.realtime:
        board_cmd.append("--no-realtime")
    # A fresh board log directory: figures of an earlier flight's log must not stand in for
    # this one's if the board writes none.
    shutil.rmtree(os.path.join(args.out, "board"), ignore_errors=True)
    os.makedirs(os.path.join(args.out, "board"))
    board_log = open(os.path.join(args.out, "board.log"), "w")
    board = subprocess.Popen(board_cmd, stdout=board_log, stderr=subprocess.STDOUT)
    try:
        sim_rc = sim.wait(timeout=args.timeout)
    except subprocess.TimeoutExpired:
        sim_rc = stop(sim)
    board_rc = stop(board)
    sim_log.close()
    board_log.close()
    print(open(os.path.join(args.out, "sim.log")).read(), end="")
    if not os.path.exists(os.path.join(args.out, "metrics.json")):
        print(open(os.path.join(args.out, "board.log")).read())
        sys.exit("hitl_flight: the simulator wrote no metrics.json")
    summary = summarize(args.out, sim_rc, board_rc)
    if not args.no_plots:
        summary["figures"] = board_figures(args)
        json.dump(summary, open(os.path.join(args.out, "hitl_summary.json"), "w"), indent=2)
    print(f"board: {json.dumps(summary['board'])}")
    frac = summary["rate_ctrl_miss_fraction"]
    print(f"board rate_ctrl: {summary['rate_ctrl_deadline_misses']} deadline misses in "
          f"{summary['rate_ctrl_runs']} runs ({100.0 * frac:.3f} %)" if frac is not None else
          "board rate_ctrl: no work-queue table")
    print(f"summary in {os.path.join(args.out, 'hitl_summary.json')}")
    return summary


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bin", required=True, help="directory of apflight and apflight-sitl")
    p.add_argument("--board-bin", help="directory of the board's apflight (default --bin): "
                   "e.g. the aarch64 image's build")
    p.add_argument("--board-emulator", default="",
                   help="command line that runs the board binary (e.g. qemu-aarch64 for the "
                   "aarch64 image)")
    p.add_argument("--out", required=True)
    p.add_argument("--realtime", action="store_true", help="the board's work queues SCHED_FIFO")
    p.add_argument("--no-plots", action="store_true",
                   help="no flight figures from the board's log")
    p.add_argument("--udp", action="store_true",
                   help="the HITL link over UDP on loopback (a free port) instead of a pty")
    p.add_argument("--board-param", action="append", default=[], help="NAME=VALUE for the board")
    p.add_argument("--dds-domain", type=int,
                   help="a trajectory flight: the board's DDS link on this domain (the simulator's "
                        "ground station flies it)")
    p.add_argument("--compare-lockstep", action="store_true",
                   help="also fly it in lockstep and print the targets")
    p.add_argument("--timeout", type=float, default=300.0, help="the whole flight [s]")
    p.add_argument("--stall-retries", type=int, default=0,
                   help="fly again (up to N times) when a failed flight's board saw a sensor "
                        "pause >= 100 ms that was not injected: the machine stalled the simulator")
    p.add_argument("--expect-gaps", type=int)
    p.add_argument("--expect-losses", type=int)
    p.add_argument("--expect-board-land-after", type=float, nargs=2, metavar=("LO_S", "HI_S"))
    p.add_argument("sitl_args", nargs=argparse.REMAINDER, help="-- then apflight-sitl options")
    args = p.parse_args()
    sitl_args = [a for a in args.sitl_args if a != "--"]
    if args.dds_domain is not None:
        sitl_args += ["--param", f"DDS_DOMAIN={args.dds_domain}"]
    os.makedirs(args.out, exist_ok=True)
    attempt = 0
    while True:
        summary = fly_once(args, sitl_args)
        failures = check(summary, args)
        stall = (summary["board"] or {}).get("longest_gap_ms", 0.0)
        if not failures or attempt >= args.stall_retries or "--hitl-gap" in sitl_args or stall < 100.0:
            break
        attempt += 1
        print(f"hitl_flight: the sensor stream stalled {stall:.0f} ms (not injected: the machine "
              f"paused the simulator), the commander's failsafe ended the flight; flying again "
              f"({attempt} of {args.stall_retries})")
    if args.compare_lockstep:
        print_targets(args, sitl_args, summary)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
