#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""tools/param_gen.py's parameter reference: short and long descriptions, the --check of a
checked-in copy, and a clear error for a malformed description."""
import os
import subprocess
import sys
import tempfile
import unittest

GEN = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "param_gen.py")

MODULE = """module_name: demo
parameters:
  DEMO_RATE_HZ:
    type: float
    default: 50.0
    min: 10.0
    max: 200.0
    unit: Hz
    description:
      short: Rate of the demo loop.
      long: Higher rates cost | more CPU.
  DEMO_ON:
    type: bool
    default: true
    description: Runs the demo.
"""


def run(*args):
    return subprocess.run([sys.executable, GEN, *args], capture_output=True, text=True, timeout=60)


class ParamGenTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.yaml = os.path.join(self.tmp.name, "module.yaml")
        self.md = os.path.join(self.tmp.name, "parameters.md")
        with open(self.yaml, "w", encoding="utf-8") as f:
            f.write(MODULE)

    def tearDown(self):
        self.tmp.cleanup()

    def test_markdown_lists_each_parameter_in_declaration_order(self):
        self.assertEqual(run("--markdown", self.md, self.yaml).returncode, 0)
        with open(self.md, encoding="utf-8") as f:
            text = f.read()
        self.assertIn("## demo", text)
        self.assertIn("| `DEMO_RATE_HZ` | Rate of the demo loop. Higher rates cost \\| more CPU. | 50 | "
                      "10 .. 200 | Hz | no |", text)
        self.assertIn("| `DEMO_ON` | Runs the demo. | true |  |  | no |", text)
        self.assertLess(text.index("DEMO_RATE_HZ"), text.index("DEMO_ON"))

    def test_tables_carry_the_short_description_only(self):
        out = os.path.join(self.tmp.name, "gen")
        self.assertEqual(run("--out", out, self.yaml).returncode, 0)
        with open(os.path.join(out, "apflight", "param", "param_table.cpp"), encoding="utf-8") as f:
            cpp = f.read()
        self.assertIn('"Rate of the demo loop."', cpp)
        self.assertNotIn("more CPU", cpp)

    def test_check_fails_with_a_diff_on_a_stale_copy(self):
        self.assertEqual(run("--markdown", self.md, self.yaml).returncode, 0)
        self.assertEqual(run("--check", self.md, self.yaml).returncode, 0)
        with open(self.yaml, "w", encoding="utf-8") as f:
            f.write(MODULE.replace("default: 50.0", "default: 60.0"))
        result = run("--check", self.md, self.yaml)
        self.assertEqual(result.returncode, 1)
        self.assertIn("+| `DEMO_RATE_HZ`", result.stdout)
        self.assertIn("make param-docs", result.stderr)

    def test_a_description_without_short_is_an_error(self):
        with open(self.yaml, "w", encoding="utf-8") as f:
            f.write(MODULE.replace("      short: Rate of the demo loop.\n", ""))
        result = run("--markdown", self.md, self.yaml)
        self.assertEqual(result.returncode, 1)
        self.assertIn("DEMO_RATE_HZ: description needs 'short'", result.stderr)
        self.assertFalse(os.path.exists(self.md))


if __name__ == "__main__":
    unittest.main()
