#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Lists the project's source files that do not carry the SPDX licence line near their top.

A source file is C++, Python, shell, CMake, JavaScript, YAML, a message definition (.msg), Kconfig
(and a board's .conf) or a Makefile under the project's own folders (fuzz corpora, package locks
and build trees are data, not source). The line must be within the first three lines (after a
shebang). Exit status 1 if any file lacks it;
--fix inserts it (in the file's comment style) instead.
"""
import argparse
import os
import sys

LICENSE = "BSD-3-Clause"
TAG = f"SPDX-License-Identifier: {LICENSE}"
ROOTS = ("src", "sitl", "tests", "tools", "cmake", "boards", "msg")
TOP_LEVEL_FILES = ("CMakeLists.txt", "Makefile", "Kconfig")
SLASH_SUFFIXES = (".cpp", ".hpp", ".h", ".c", ".mjs", ".js")
HASH_SUFFIXES = (".py", ".sh", ".cmake", ".yaml", ".yml", ".sbatch", ".msg", ".conf")
HASH_NAMES = ("CMakeLists.txt", "Makefile", "Kconfig")
SKIPPED_DIRS = {"corpus", "node_modules", "build", "__pycache__", ".git"}
HEAD_LINES = 3


def comment_prefix(path: str):
    """The line-comment token of a source file, or None when the file is not source."""
    name = os.path.basename(path)
    if name.endswith(SLASH_SUFFIXES):
        return "//"
    if name.endswith(HASH_SUFFIXES) or name in HASH_NAMES:
        return "#"
    try:
        with open(path, "rb") as f:
            return "#" if f.read(2) == b"#!" else None  # extension-less scripts
    except OSError:
        return None


def source_files(root: str):
    for name in TOP_LEVEL_FILES:
        path = os.path.join(root, name)
        if os.path.isfile(path):
            yield path
    for top in ROOTS:
        for folder, dirs, files in os.walk(os.path.join(root, top)):
            dirs[:] = sorted(d for d in dirs if d not in SKIPPED_DIRS)
            for name in sorted(files):
                path = os.path.join(folder, name)
                if comment_prefix(path):
                    yield path


def has_tag(path: str) -> bool:
    with open(path, encoding="utf-8", errors="replace") as f:
        head = [f.readline() for _ in range(HEAD_LINES)]
    return any(TAG in line for line in head)


def insert_tag(path: str) -> None:
    with open(path, encoding="utf-8") as f:
        lines = f.readlines()
    at = 1 if lines and lines[0].startswith("#!") else 0
    lines.insert(at, f"{comment_prefix(path)} {TAG}\n")
    with open(path, "w", encoding="utf-8") as f:
        f.writelines(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=os.path.join(os.path.dirname(__file__), ".."),
                        help="the project's top folder (default: this script's parent)")
    parser.add_argument("--fix", action="store_true", help="insert the line where it is missing")
    args = parser.parse_args()
    if not os.path.isdir(os.path.join(args.root, "src")):
        print(f"check_spdx: {args.root} has no src/ folder: not the project's top", file=sys.stderr)
        return 2
    missing = [p for p in source_files(args.root) if not has_tag(p)]
    for path in missing:
        if args.fix:
            insert_tag(path)
        print(f"{'added' if args.fix else 'missing'} '{TAG}': {os.path.relpath(path, args.root)}")
    if missing and not args.fix:
        print(f"check_spdx: {len(missing)} source file(s) without the licence line "
              f"(tools/check_spdx.py --fix adds it)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
