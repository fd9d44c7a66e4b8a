#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The measured tables of docs/results.md, written from the JSON summaries in docs/results/.

usage: results_tables.py plan  --build DIR [--results DIR] [--runs DIR]
       results_tables.py write [--results DIR] [--doc FILE]
       results_tables.py check [--results DIR] [--doc FILE]

  plan   plans every scenario of the planner table with DIR/bin/apflight-plan (one process each,
         plan_metrics.json beside each trajectory under --runs) into planner.json / planner.md.
  write  replaces each generated block of --doc (between `<!-- results_tables: NAME -->` and
         `<!-- end NAME -->`) by the table made from planner.json, benchmark.json and
         transition_<airframe>.json, each with the command and the commit the JSON records.
  check  the same without writing: exit status 1 when a block differs from what its JSON gives.

`make results` runs `plan`, the benchmark and transition experiments (tools/apflight_experiments.py)
and `write`.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import provenance  # noqa: E402

SRC = provenance.SRC
# The planner table's rows: (scenario, cruise speed m/s).
PLANS = [("circle", 8), ("circle", 10), ("circle", 12), ("circle", 14), ("figure8", 12), ("line", 10),
         ("transition_fast", 12), ("hover", 1)]
BENCHMARK_CONTROLLERS = ["ap-mpc", "phi-mpc", "hf-mpc", "cascaded-pid"]
TRANSITION_AIRFRAMES = ["phi_theory", "ma_bspline", "lyu_global"]


def load_json(path):
    with open(path) as f:
        return json.load(f)


def provenance_line(summaries):
    """"Command: `...`, commit `...`" for one or more JSON summaries (one commit named once)."""
    commands = "; ".join(f"`{s['command']}`" for s in summaries)
    commits = sorted({s.get("commit", "not recorded") for s in summaries})
    return f"Command: {commands}; commit `{'`, `'.join(commits)}`."


# ----------------------------------------------------------------------------------------------
# planner

def plan_one(build, runs, scenario, speed_mps):
    """Plans one scenario in its own process; its plan_metrics.json, or an error text."""
    out = os.path.join(runs, f"{scenario}_{speed_mps:g}")
    os.makedirs(out, exist_ok=True)
    cmd = [os.path.join(build, "bin", "apflight-plan"), "--scenario", scenario, "--speed", f"{speed_mps:g}",
           "--out", os.path.join(out, "traj.json")]
    start = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall_ms = 1e3 * (time.monotonic() - start)
    if p.returncode != 0:
        return {"scenario": scenario, "speed_mps": speed_mps, "error": f"exit {p.returncode}: {p.stderr.strip()}"}
    m = load_json(os.path.join(out, "plan_metrics.json"))
    m["process_wall_ms"] = wall_ms
    return m


def planner_row(m):
    if "error" in m:
        return f"| {m['scenario']} | {m['speed_mps']:g} | — | — | — | — | — | {m['error']} |"
    return (f"| {m['scenario']} | {m['speed_mps']:g} | {m['iterations']} | {m['plan_ms']:.1f} | "
            f"{m['total_time_s']:.1f} | {m['peak_speed_mps']:.2f} | {m['forward_transition_s']:.2f} / "
            f"{m['backward_transition_s']:.2f} | {m['max_violation_frac']:.3g} |")


def planner_table(summary):
    return ["| scenario | speed m/s | iterations | plan ms | duration s | peak speed m/s | "
            "fwd / back transition s | largest violation |",
            "|---|---|---|---|---|---|---|---|"] + [planner_row(m) for m in summary["plans"]]


def plan(a):
    plans = [plan_one(a.build, a.runs, s, v) for s, v in PLANS]
    summary = {"command": provenance.command_line("tools/results_tables.py"), "commit": provenance.source_commit(),
               "plans": plans}
    with open(os.path.join(a.results, "planner.json"), "w") as f:
        f.write(json.dumps(summary, indent=1) + "\n")
    text = "\n".join(["# Planner: every scenario of the planner table", "", provenance_line([summary]), ""] +
                     planner_table(summary)) + "\n"
    with open(os.path.join(a.results, "planner.md"), "w") as f:
        f.write(text)
    print(text, end="")
    return 1 if any("error" in m for m in plans) else 0


# ----------------------------------------------------------------------------------------------
# benchmark and transitions

def benchmark_cell(r):
    if r is None:
        return "not flown"
    if not r["ok"]:
        return f"CRASH ({r.get('crash_reason') or 'failed'})"
    return f"{r['rmse_m']:.3f} / {r['maxae_m']:.2f} / {r['max_sideslip_deg']:.1f}°"


def benchmark_table(summary):
    by = {(r["airframe"], float(r["speed_mps"]), r["controller"]): r for r in summary["runs"]}
    cells = sorted({(af, v) for af, v, _ in by})
    lines = ["| airframe | speed m/s | " + " | ".join(BENCHMARK_CONTROLLERS) + " |",
             "|---|---|" + "---|" * len(BENCHMARK_CONTROLLERS)]
    for af, v in cells:
        row = " | ".join(benchmark_cell(by.get((af, v, c))) for c in BENCHMARK_CONTROLLERS)
        lines.append(f"| {af} | {v:g} | {row} |")
    return lines


def transition_row(airframe, r):
    f = lambda k, fmt: (fmt % r[k]) if r.get(k) is not None else "—"  # noqa: E731
    result = "ok" if r["ok"] else f"CRASH: {r.get('crash_reason') or 'failed'}"
    return (f"| {airframe} | {r['controller']} | {r['level']} | {r['a_max']:g} / {r['a_min']:g} | "
            f"{f('fwd_s', '%.2f')} | {f('fwd_peak_accel_mps2', '%.1f')} | {f('fwd_height_maxae_m', '%.2f')} | "
            f"{f('back_s', '%.2f')} | {f('back_peak_decel_mps2', '%.1f')} | {f('back_height_maxae_m', '%.2f')} | "
            f"{f('maxae_m', '%.2f')} | {result} |")


def transition_table(summaries):
    lines = ["| airframe | controller | level | a_max / a_min | fwd s | fwd peak a_t m/s² | fwd height MaxAE m | "
             "back s | back peak decel m/s² | back height MaxAE m | whole MaxAE m | result |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for airframe, s in summaries:
        runs = sorted(s["runs"], key=lambda r: (r["level"], r["controller"] != "ap-mpc"))
        lines += [transition_row(airframe, r) for r in runs]
    return lines


# ----------------------------------------------------------------------------------------------
# the generated blocks of the results document

def blocks(results):
    """Each block's name and its text (provenance line, blank line, table), from the JSON in `results`."""
    planner = load_json(os.path.join(results, "planner.json"))
    bench = load_json(os.path.join(results, "benchmark.json"))
    trans = [(af, load_json(os.path.join(results, f"transition_{af}.json"))) for af in TRANSITION_AIRFRAMES]
    return {"planner": [provenance_line([planner]), ""] + planner_table(planner),
            "benchmark": [provenance_line([bench]), ""] + benchmark_table(bench),
            "transitions": [provenance_line([s for _, s in trans]), ""] + transition_table(trans)}


def fill(doc_text, generated):
    """`doc_text` with every generated block replaced; a block missing from the document is an error."""
    for name, lines in generated.items():
        pattern = re.compile(rf"(<!-- results_tables: {name} -->\n).*?(<!-- end {name} -->)", re.S)
        if not pattern.search(doc_text):
            raise ValueError(f"no block '<!-- results_tables: {name} -->' ... '<!-- end {name} -->'")
        doc_text = pattern.sub(lambda m: m.group(1) + "\n".join(lines) + "\n" + m.group(2), doc_text)
    return doc_text


def write_or_check(a):
    with open(a.doc) as f:
        old = f.read()
    try:
        new = fill(old, blocks(a.results))
    except (OSError, KeyError, ValueError) as e:
        sys.stderr.write(f"results_tables: {e}\n")
        return 2
    if a.cmd == "check":
        if new != old:
            sys.stderr.write(f"{a.doc}: a generated table differs from {a.results}/*.json "
                             "(run tools/results_tables.py write)\n")
            return 1
        return 0
    with open(a.doc, "w") as f:
        f.write(new)
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("plan")
    p.add_argument("--build", default="build/sitl_default")
    p.add_argument("--runs", default="out/plan")
    for name in ("plan", "write", "check"):
        q = p if name == "plan" else sub.add_parser(name)
        q.add_argument("--results", default=os.path.join(SRC, "docs", "results"))
        if name != "plan":
            q.add_argument("--doc", default=os.path.join(SRC, "docs", "results.md"))
    a = ap.parse_args()
    return plan(a) if a.cmd == "plan" else write_or_check(a)


if __name__ == "__main__":
    sys.exit(main())
