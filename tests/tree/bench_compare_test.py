#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""tools/bench_compare.py: medians compared in the time Google Benchmark reports, changes above the
threshold marked, changed counters listed and timing counters left out."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

TOOL = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "bench_compare.py")


def row(name, aggregate, cpu_ns, real_ns, **counters):
    return {"name": f"{name}_{aggregate}", "run_name": name, "run_type": "aggregate", "aggregate_name": aggregate,
            "repetitions": 5, "threads": 1, "iterations": 5, "real_time": real_ns, "cpu_time": cpu_ns,
            "time_unit": "ns", **counters}


class BenchCompareTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def dump(self, name, rows):
        path = os.path.join(self.tmp.name, name)
        with open(path, "w") as f:
            json.dump({"context": {}, "benchmarks": rows}, f)
        return path

    def compare(self, before, after):
        return subprocess.run([sys.executable, TOOL, before, after], capture_output=True, text=True, timeout=60)

    def test_medians_changes_and_counters(self):
        before = self.dump("before.json", [
            row("BM_Fast", "mean", 100.0, 100.0), row("BM_Fast", "median", 10.0, 99.0),
            row("BM_Step/manual_time", "median", 500.0, 1000.0, qp_iterations=4.0, wall_p99_us=12.0),
            row("BM_Gone", "median", 1.0, 1.0)])
        after = self.dump("after.json", [
            row("BM_Fast", "median", 10.5, 50.0),
            row("BM_Step/manual_time", "median", 900.0, 1200.0, qp_iterations=5.0, wall_p99_us=30.0)])
        r = self.compare(before, after)
        self.assertEqual(r.returncode, 0, r.stderr)
        # CPU time for an ordinary benchmark (not the mean, not the real time): +5 %, not marked.
        self.assertIn("| `BM_Fast` | 10 ns | 10.5 ns | +5.0 |  |", r.stdout)
        # Manual time for /manual_time: +20 %, marked; the QP iterations listed, the p99 time not.
        self.assertIn("| `BM_Step/manual_time` | 1 µs | 1.2 µs | **+20.0** | qp_iterations 4 → 5 |", r.stdout)
        self.assertIn("only in the first run: `BM_Gone`", r.stdout)

    def test_runs_without_a_common_median_and_bad_files(self):
        a = self.dump("a.json", [row("BM_A", "median", 1.0, 1.0)])
        b = self.dump("b.json", [row("BM_B", "median", 1.0, 1.0)])
        self.assertEqual(self.compare(a, b).returncode, 1)
        r = self.compare(a, os.path.join(self.tmp.name, "missing.json"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("bench_compare:", r.stderr)


if __name__ == "__main__":
    unittest.main()
