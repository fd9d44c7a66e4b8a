#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Compares the medians of two Google Benchmark runs (apflight_bench --benchmark_out=FILE.json with
--benchmark_repetitions=N --benchmark_report_aggregates_only=true).

usage: bench_compare.py BEFORE.json AFTER.json [--threshold PCT]

Prints a Markdown table: benchmark, median before, median after, change %, and the user counters
that are not times (QP iterations, active bounds, failures) and differ between the two runs. The time compared is the one Google
Benchmark reports: the manual time for `/manual_time` benchmarks, the CPU time for all others.
Rows whose change exceeds --threshold (default 10 %) are marked; the exit status is 0 unless a
file cannot be read (2) or the two runs share no benchmark (1).
"""
import argparse
import json
import sys

# The fields Google Benchmark writes for every row; everything else in a row is a user counter.
STANDARD_FIELDS = {"real_time", "cpu_time", "iterations", "repetitions", "repetition_index", "threads",
                   "family_index", "per_family_instance_index", "run_name", "run_type", "aggregate_name",
                   "aggregate_unit", "time_unit", "name"}
# Counters that are times or rates vary from run to run like the time itself; the others (QP
# iterations, active bounds, failures, solver steps) are what the code computed. Those that are
# averages over Google Benchmark's iteration count (chosen by time) move in the fourth digit, so
# a counter counts as changed above 0.1 %.
TIMING_COUNTER_SUFFIXES = ("_us", "_ms", "_per_second", "_per_iteration")
COUNTER_TOLERANCE = 1e-3
NS_PER = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def medians(path):
    """{run_name: median row} of one benchmark JSON file."""
    with open(path) as f:
        data = json.load(f)
    rows = {}
    for b in data.get("benchmarks", []):
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median":
            rows[b["run_name"]] = b
    return rows


def reported_ns(row):
    key = "real_time" if "manual_time" in row["run_name"] else "cpu_time"
    return row[key] * NS_PER[row.get("time_unit", "ns")]


def pretty(ns):
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def counter_changes(before, after):
    """The counters other than times whose medians differ by more than COUNTER_TOLERANCE, as 'name a → b'."""
    out = []
    for k in sorted(set(before) | set(after)):
        if k in STANDARD_FIELDS or k.endswith(TIMING_COUNTER_SUFFIXES) or not isinstance(before.get(k, 0.0), (int, float)):
            continue
        a, b = before.get(k), after.get(k)
        if a is None or b is None or abs(a - b) > COUNTER_TOLERANCE * max(abs(a), abs(b), 1e-300):
            out.append(f"{k} {a:.4g} → {b:.4g}" if a is not None and b is not None else f"{k} only in one run")
    return "; ".join(out)


def table(before, after, threshold_pct):
    lines = ["| benchmark | median before | median after | change % | counters that differ |",
             "|---|---|---|---|---|"]
    for name in [n for n in before if n in after]:
        b, a = reported_ns(before[name]), reported_ns(after[name])
        change = 100.0 * (a / b - 1.0) if b > 0 else float("nan")
        cell = f"**{change:+.1f}**" if abs(change) > threshold_pct else f"{change:+.1f}"
        lines.append(f"| `{name}` | {pretty(b)} | {pretty(a)} | {cell} | {counter_changes(before[name], after[name])} |")
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--threshold", type=float, default=10.0, help="mark changes above this many percent")
    a = ap.parse_args()
    try:
        before, after = medians(a.before), medians(a.after)
    except (OSError, ValueError, KeyError) as e:
        sys.stderr.write(f"bench_compare: {e}\n")
        return 2
    lines = table(before, after, a.threshold)
    if len(lines) == 2:
        sys.stderr.write("bench_compare: the two runs share no benchmark with a median (run with repetitions)\n")
        return 1
    print("\n".join(lines))
    for name in sorted(set(before) ^ set(after)):
        print(f"only in {'the first' if name in before else 'the second'} run: `{name}`")
    return 0


if __name__ == "__main__":
    sys.exit(main())
