#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""tools/results_tables.py: the results document's generated blocks follow their JSON, carry the
command and the commit, and --check catches a table that no longer matches."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

TOOL = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "results_tables.py")
AIRFRAMES = ["phi_theory", "ma_bspline", "lyu_global"]

DOC = """# Results

text before
<!-- results_tables: planner -->
stale
<!-- end planner -->
between
<!-- results_tables: benchmark -->
<!-- end benchmark -->
<!-- results_tables: transitions -->
<!-- end transitions -->
text after
"""


def plan(scenario, speed, iterations):
    return {"scenario": scenario, "speed_mps": speed, "iterations": iterations, "plan_ms": 9.44,
            "total_time_s": 18.02, "peak_speed_mps": 11.84, "forward_transition_s": 4.55,
            "backward_transition_s": 4.556, "max_violation_frac": 0.0}


def bench_run(controller, ok=True):
    return {"airframe": "lyu_global", "speed_mps": 12, "controller": controller, "ok": ok, "rmse_m": 0.0541,
            "maxae_m": 0.114, "max_sideslip_deg": 1.43, "crash_reason": None if ok else "ground contact"}


def transition_run(controller, level):
    return {"controller": controller, "level": level, "a_max": 4.0, "a_min": 4.5, "ok": True, "maxae_m": 0.2,
            "fwd_s": 2.85, "back_s": 2.34, "fwd_height_maxae_m": 0.05, "back_height_maxae_m": 0.03,
            "fwd_peak_accel_mps2": 4.3, "back_peak_decel_mps2": 6.5}


def run(*args):
    return subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True, timeout=60)


class ResultsTablesTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.results = self.tmp.name
        self.doc = os.path.join(self.tmp.name, "results.md")
        with open(self.doc, "w") as f:
            f.write(DOC)
        self.dump("planner.json", {"command": "tools/results_tables.py plan", "commit": "abc1234",
                                   "plans": [plan("circle", 12, 115), {"scenario": "line", "speed_mps": 10,
                                                                       "error": "exit 2: bad route"}]})
        self.dump("benchmark.json", {"command": "apflight-experiments benchmark", "commit": "abc1234",
                                     "runs": [bench_run("ap-mpc"), bench_run("hf-mpc", ok=False)]})
        for af in AIRFRAMES:
            self.dump(f"transition_{af}.json", {"command": f"apflight-experiments transition --airframe {af}",
                                                "commit": "def5678",
                                                "runs": [transition_run("linear-transition", 1),
                                                         transition_run("ap-mpc", 1)]})

    def tearDown(self):
        self.tmp.cleanup()

    def dump(self, name, value):
        with open(os.path.join(self.results, name), "w") as f:
            json.dump(value, f)

    def tool(self, cmd):
        return run(cmd, "--results", self.results, "--doc", self.doc)

    def text(self):
        with open(self.doc) as f:
            return f.read()

    def test_write_fills_every_block_and_keeps_the_rest(self):
        self.assertEqual(self.tool("write").returncode, 0)
        text = self.text()
        self.assertNotIn("stale", text)
        for kept in ("text before", "between", "text after"):
            self.assertIn(kept, text)
        self.assertIn("Command: `tools/results_tables.py plan`; commit `abc1234`.", text)
        self.assertIn("| circle | 12 | 115 | 9.4 | 18.0 | 11.84 | 4.55 / 4.56 | 0 |", text)
        self.assertIn("| line | 10 | — | — | — | — | — | exit 2: bad route |", text)
        self.assertIn("| lyu_global | 12 | 0.054 / 0.11 / 1.4° | not flown | CRASH (ground contact) | not flown |",
                      text)
        # Three transition files on one commit: the commit is named once, every command is quoted.
        self.assertIn("--airframe lyu_global`; commit `def5678`.", text)
        self.assertEqual(text.count("| phi_theory | ap-mpc | 1 |"), 1)
        self.assertLess(text.index("| phi_theory | ap-mpc | 1 |"), text.index("| phi_theory | linear-transition | 1 |"))

    def test_check_accepts_a_written_document_and_rejects_a_changed_figure(self):
        self.assertEqual(self.tool("write").returncode, 0)
        self.assertEqual(self.tool("check").returncode, 0)
        changed = bench_run("ap-mpc")
        changed["rmse_m"] = 0.0612
        self.dump("benchmark.json", {"command": "apflight-experiments benchmark", "commit": "abc1234",
                                     "runs": [changed]})
        r = self.tool("check")
        self.assertEqual(r.returncode, 1)
        self.assertIn("differs", r.stderr)
        self.assertNotIn("0.061", self.text())

    def test_a_missing_block_is_a_clear_error(self):
        with open(self.doc, "w") as f:
            f.write(DOC.replace("<!-- end benchmark -->\n", ""))
        r = self.tool("write")
        self.assertEqual(r.returncode, 2)
        self.assertIn("results_tables: benchmark", r.stderr)


if __name__ == "__main__":
    unittest.main()
