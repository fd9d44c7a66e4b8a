# SPDX-License-Identifier: BSD-3-Clause
"""Running many independent apflight-sitl flights: one process and one output directory per job.

Shared by tools/sitl_grid.py and tools/apflight_experiments.py. A job is a name (its directory
under the run root) and the apflight-sitl arguments; its result is the metrics.json it wrote.
Jobs can run here in parallel (with a progress bar) or be written out as shell command lines
(one per line, for GNU parallel or a Slurm array) and collected afterwards from the directories.
"""
import concurrent.futures as cf
import json
import os
import shlex
import shutil
import subprocess
import sys
import time


class Job:
    def __init__(self, name, args, post=None):
        self.name = name        # directory under the run root
        self.args = list(args)  # apflight-sitl arguments (without --out)
        self.post = post or []  # further commands, each an argument list; {dir} is the job directory

    def commands(self, build, root):
        d = os.path.join(root, self.name)
        cmds = [[os.path.join(build, "bin", "apflight-sitl")] + self.args +
                ["--out", d, "--no-plots", "--quiet"]]
        for c in self.post:
            cmds.append([x.replace("{dir}", d).replace("{bin}", os.path.join(build, "bin")) for x in c])
        return cmds

    def shell_line(self, build, root):
        return " && ".join(" ".join(shlex.quote(x) for x in c) for c in self.commands(build, root))


def load_metrics(root, job):
    try:
        with open(os.path.join(root, job.name, "metrics.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {"crashed": True, "crash_reason": "no metrics"}


def run_job(build, root, job):
    """Runs one job; returns (exit status of the flight, metrics)."""
    rc = 0
    for i, c in enumerate(job.commands(build, root)):
        if i == 0:  # a fresh directory: no stale metrics or logs of an earlier run
            shutil.rmtree(os.path.join(root, job.name), ignore_errors=True)
            os.makedirs(os.path.join(root, job.name))
        p = subprocess.run(c, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if i == 0:
            rc = p.returncode
            if rc == 2:  # bad input: nothing flown, nothing to post-process
                sys.stderr.write(f"\n{job.name}: {p.stdout.strip()[-400:]}\n")
                break
    return rc, load_metrics(root, job)


def run_jobs(build, root, jobs, workers, progress=True):
    """Runs the jobs on `workers` parallel processes; returns [(job, rc, metrics)] in job order."""
    results = [None] * len(jobs)
    t0 = time.monotonic()
    done = 0

    tty = sys.stderr.isatty()
    last_tenth = [-1]

    def bar():
        if not tty:  # a log file: one line per tenth, not a carriage-return stream
            if 10 * done // max(len(jobs), 1) == last_tenth[0]:
                return
            last_tenth[0] = 10 * done // max(len(jobs), 1)
        el = time.monotonic() - t0
        eta = el / done * (len(jobs) - done) if done else 0.0
        n = 30 * done // max(len(jobs), 1)
        sys.stderr.write(f"{chr(13) if tty else ''}  [{'#' * n}{'.' * (30 - n)}] {done}/{len(jobs)}  "
                         f"{el:6.0f} s elapsed, ~{eta:4.0f} s left {'' if tty else chr(10)}")
        sys.stderr.flush()

    with cf.ThreadPoolExecutor(max_workers=max(1, workers)) as ex:
        futs = {ex.submit(run_job, build, root, j): i for i, j in enumerate(jobs)}
        if progress:
            bar()
        for f in cf.as_completed(futs):
            i = futs[f]
            rc, m = f.result()
            results[i] = (jobs[i], rc, m)
            done += 1
            if progress:
                bar()
    if progress:
        sys.stderr.write("\n")
    return results


def emit_jobs(path, build, root, jobs):
    with open(path, "w") as f:
        for j in jobs:
            f.write(j.shell_line(build, root) + "\n")


def collect(root, jobs):
    """Results of jobs already flown (e.g. on other machines) from their directories."""
    out = []
    for j in jobs:
        m = load_metrics(root, j)
        # apflight-sitl exits 1 on a crash or an unfinished mission ("failure"), 0 when flown.
        out.append((j, 1 if m.get("crashed") or "failure" in m else 0, m))
    return out
