#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that README.md describes the product as built: every `--option` it names is an
option of one of the apps (their --help, subcommands included), every make target it names
exists in the Makefile, every file it links exists, and .ci/run runs the README's test command.
With --run it also runs the README's commands as written, in a scratch directory with the apps
on PATH: each `apflight-...` command without placeholders (an app named alone runs with
--help), and `make sitl SITL_ARGS="..."` as the flight make sitl flies (tools/run_sitl.sh, after
its build). Commands with placeholders (FILE, N E D, a|b choices) or that wait for a peer
(--offboard, --hitl, a ground station command) are listed as not run.

usage: check_readme.py --bin BUILD/bin [--root SRC] [--readme FILE] [--run]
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


PLACEHOLDER_RE = re.compile(r"^[A-Z][A-Z0-9_]*(?:[.=@:][A-Z0-9_.=@:]*)?$")
NEEDS_PEER = ("--offboard", "--hitl", "apflight-gcs mission", "apflight-gcs goto")


def readme_commands(text):
    apps = "|".join(re.escape(a) for a in sorted(APPS, key=len, reverse=True))
    spans = re.findall(r"`([^`\n]+)`", text)
    return [c for c in dict.fromkeys(spans) if re.match(rf"^(?:{apps})(?:\s|$)|^make sitl\b", c)]


def run_commands(text, bin_dir, root):
    """Runs the README's runnable commands; returns the problems."""
    import shlex
    import tempfile
    problems, ran, skipped = [], [], []
    env = dict(os.environ, PATH=os.path.abspath(bin_dir) + os.pathsep + os.environ.get("PATH", ""))
    with tempfile.TemporaryDirectory() as scratch:
        for cmd in readme_commands(text):
            words = shlex.split(cmd)
            if any(p in cmd for p in NEEDS_PEER):
                skipped.append((cmd, "needs a vehicle or a link peer"))
                continue
            if any(PLACEHOLDER_RE.match(w) or "|" in w for w in words[1:]):
                skipped.append((cmd, "has placeholders"))
                continue
            if words[:2] == ["make", "sitl"]:
                extra = []
                for w in words[2:]:
                    if w.startswith("SITL_ARGS="):
                        extra = shlex.split(w[len("SITL_ARGS="):])
                argv = ["bash", os.path.join(root, "tools", "run_sitl.sh"),
                        os.path.dirname(os.path.abspath(bin_dir))] + extra
                env_run = dict(env, APFLIGHT_SITL_OUT=os.path.join(scratch, "sitl"))
            else:
                argv = words if len(words) > 1 else words + ["--help"]
                env_run = env
            try:
                r = subprocess.run(argv, cwd=scratch, env=env_run, capture_output=True, text=True,
                                   timeout=300)
                rc, out = r.returncode, r.stdout + r.stderr
            except (OSError, subprocess.TimeoutExpired) as e:
                rc, out = -1, str(e)
            ran.append(cmd)
            if rc != 0:
                problems.append(f"command `{cmd}` exited {rc}: {out.strip()[-300:]}")
    for cmd in ran:
        print(f"ran: {cmd}")
    for cmd, why in skipped:
        print(f"not run ({why}): {cmd}")
    if not ran:
        problems.append("no README command could be run")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, help="directory of the built apps")
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--readme", help="README to check (default ROOT/README.md)")
    ap.add_argument("--run", action="store_true", help="also run the README's commands")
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
    if a.run:
        problems += run_commands(text, a.bin, a.root)
    for p in problems:
        print(f"{readme}: {p}")
    if not problems:
        print(f"check_readme: {readme} holds ({len(options)} app options known)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
