#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that README.md describes the product as built: every `--option` it names is an
option of one of the apps (their --help, subcommands included), every make target it names
exists in the Makefile, every file it links exists, and .ci/run runs the README's test command.

usage: check_readme.py --bin BUILD/bin [--root SRC] [--readme FILE]
Exit status 0: the README holds; 1: it names something that does not exist (listed); 2: bad
input (no README, no apps).
"""
import argparse
import os
import re
import subprocess
import sys

APPS = ["apflight-sitl", "apflight-plan", "apflight-gcs", "apflight-ulog", "apflight-airframe",
        "apflight-experiments", "apflight"]
OPTION_RE = re.compile(r"(?<![\w-])--[a-z][a-z0-9-]*")
MAKE_RE = re.compile(r"`make ([a-z][a-z0-9-]*)")
LINK_RE = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


def help_text(exe, args):
    try:
        r = subprocess.run([exe] + args + ["--help"], capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return ""
    return r.stdout + r.stderr


def subcommands(text):
    """Names listed under a 'Subcommands:' (CLI11) or '{a,b}' (argparse) heading."""
    names = []
    m = re.search(r"Subcommands:\n((?:  \S.*\n?)+)", text)
    if m:
        names += [line.split()[0] for line in m.group(1).splitlines() if line.strip()]
    m = re.search(r"\{([a-z0-9_,-]+)\}", text)
    if m:
        names += m.group(1).split(",")
    return names


def app_options(bin_dir):
    options = set()
    found = 0
    for app in APPS:
        exe = os.path.join(bin_dir, app)
        if not os.access(exe, os.X_OK):
            continue
        found += 1
        top = help_text(exe, [])
        options |= set(OPTION_RE.findall(top))
        for sub in subcommands(top):
            text = help_text(exe, [sub])
            options |= set(OPTION_RE.findall(text))
            for subsub in subcommands(text):
                options |= set(OPTION_RE.findall(help_text(exe, [sub, subsub])))
    return options, found


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, help="directory of the built apps")
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--readme", help="README to check (default ROOT/README.md)")
    a = ap.parse_args()
    readme = a.readme or os.path.join(a.root, "README.md")
    try:
        text = open(readme, encoding="utf-8").read()
        makefile = open(os.path.join(a.root, "Makefile"), encoding="utf-8").read()
        ci = open(os.path.join(a.root, ".ci", "run"), encoding="utf-8").read()
    except OSError as e:
        print(f"check_readme: {e}", file=sys.stderr)
        return 2
    options, found = app_options(a.bin)
    if found == 0:
        print(f"check_readme: no apps in {a.bin}", file=sys.stderr)
        return 2
    problems = []
    for opt in sorted(set(OPTION_RE.findall(text)) - options):
        problems.append(f"option {opt} is not an option of any app")
    targets = set(re.findall(r"^([a-z][a-z0-9-]*):", makefile, re.M))
    for t in sorted(set(MAKE_RE.findall(text)) - targets):
        problems.append(f"make target '{t}' is not in the Makefile")
    for link in sorted(set(LINK_RE.findall(text))):
        if re.match(r"[a-z]+://", link):
            continue
        if not os.path.exists(os.path.join(os.path.dirname(readme), link)) and \
                not os.path.exists(os.path.join(a.root, link)):
            problems.append(f"link {link} names no file")
    if not re.search(r"^\s*make test\s*$", ci, re.M):
        problems.append(".ci/run does not run the README's test command (make test)")
    for p in problems:
        print(f"{readme}: {p}")
    if not problems:
        print(f"check_readme: {readme} holds ({len(options)} app options known)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
