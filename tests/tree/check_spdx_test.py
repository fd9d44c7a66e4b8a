#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""tools/check_spdx.py on a small made-up tree: it names the file without the line, fails, and
--fix inserts the line after a shebang and in the file's comment style."""
import os
import subprocess
import sys
import tempfile
import unittest

CHECKER = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "check_spdx.py")
TAG = "SPDX-License-Identifier: BSD-3-Clause"


def write(root, rel, text):
    path = os.path.join(root, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def run(root, *extra):
    return subprocess.run([sys.executable, CHECKER, "--root", root, *extra],
                          capture_output=True, text=True, timeout=60)


class CheckSpdxTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        write(self.root, "src/lib/good.cpp", f"// {TAG}\nint x;\n")
        write(self.root, "src/lib/fuzz/corpus/blob", "#!not a script\n")

    def tearDown(self):
        self.tmp.cleanup()

    def test_passes_when_every_file_has_the_line(self):
        result = run(self.root)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)

    def test_fails_and_names_a_file_without_the_line(self):
        write(self.root, "sitl/plant/bad.hpp", "#pragma once\n")
        write(self.root, "tools/bad.py", "#!/usr/bin/env python3\nprint(1)\n")
        result = run(self.root)
        self.assertEqual(result.returncode, 1)
        self.assertIn("sitl/plant/bad.hpp", result.stdout)
        self.assertIn("tools/bad.py", result.stdout)
        self.assertNotIn("good.cpp", result.stdout)
        self.assertNotIn("corpus", result.stdout)

    def test_fix_inserts_the_line_in_the_files_comment_style(self):
        cpp = write(self.root, "src/lib/bad.cpp", "#include <x>\n")
        sh = write(self.root, "tools/run.sh", "#!/bin/sh\necho hi\n")
        cmake = write(self.root, "cmake/CMakeLists.txt", "project(x)\n")
        self.assertEqual(run(self.root, "--fix").returncode, 0)
        self.assertEqual(run(self.root).returncode, 0)
        with open(cpp, encoding="utf-8") as f:
            self.assertEqual(f.read(), f"// {TAG}\n#include <x>\n")
        with open(sh, encoding="utf-8") as f:
            self.assertEqual(f.read(), f"#!/bin/sh\n# {TAG}\necho hi\n")
        with open(cmake, encoding="utf-8") as f:
            self.assertEqual(f.read(), f"# {TAG}\nproject(x)\n")

    def test_refuses_a_folder_that_is_not_a_project(self):
        with tempfile.TemporaryDirectory() as empty:
            self.assertEqual(run(empty).returncode, 2)


if __name__ == "__main__":
    unittest.main()
