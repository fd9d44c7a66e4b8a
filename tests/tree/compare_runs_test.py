#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""tools/compare_runs.py on made-up run folders: wall-clock fields may differ, a metric, a ULog
byte or a missing run may not."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

TOOL = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "compare_runs.py")


def make_run(root, name, metrics, ulog=b"ULog\x01\x02"):
    d = os.path.join(root, name)
    os.makedirs(d)
    with open(os.path.join(d, "metrics.json"), "w", encoding="utf-8") as f:
        json.dump(metrics, f)
    with open(os.path.join(d, "flight_000.ulg"), "wb") as f:
        f.write(ulog)


def run(*args):
    return subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True, timeout=60)


class CompareRunsTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.base = os.path.join(self.tmp.name, "base")
        self.new = os.path.join(self.tmp.name, "new")
        make_run(self.base, "hover", {"rmse_m": 0.05, "wall_s": 3.0, "mpc_solve_us": {"median": 300}})
        make_run(self.base, "circle", {"rmse_m": 0.07, "plan_ms": 10.0})

    def tearDown(self):
        self.tmp.cleanup()

    def test_wall_clock_fields_may_differ(self):
        make_run(self.new, "hover", {"rmse_m": 0.05, "wall_s": 9.0, "mpc_solve_us": {"median": 1}})
        make_run(self.new, "circle", {"rmse_m": 0.07, "plan_ms": 99.0})
        result = run(self.base, self.new)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertIn("2 of 2 runs identical", result.stdout)

    def test_a_metric_a_log_byte_or_a_missing_run_differs(self):
        make_run(self.new, "hover", {"rmse_m": 0.051, "wall_s": 3.0})
        make_run(self.new, "circle", {"rmse_m": 0.07}, ulog=b"ULog\x01\x03")
        result = run(self.base, self.new)
        self.assertEqual(result.returncode, 1)
        self.assertIn("| hover | DIFFER | identical |", result.stdout)
        self.assertIn("| circle | identical | DIFFERS |", result.stdout)
        os.rename(os.path.join(self.new, "circle"), os.path.join(self.new, "renamed"))
        result = run(self.base, self.new)
        self.assertEqual(result.returncode, 1)
        self.assertIn("| circle | MISSING | MISSING |", result.stdout)

    def test_bad_input_exits_2(self):
        self.assertEqual(run(self.base, os.path.join(self.tmp.name, "nowhere")).returncode, 2)
        os.makedirs(self.new)
        self.assertEqual(run(self.new, self.base).returncode, 2)  # no run to compare


if __name__ == "__main__":
    unittest.main()
