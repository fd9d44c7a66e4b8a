# SPDX-License-Identifier: BSD-3-Clause
"""Where a measured figure comes from: the command line that made it and the commit it ran on."""
import os
import shlex
import subprocess
import sys

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def command_line(program):
    """`program` followed by this process's arguments, quoted as a shell would need them."""
    return program + " " + " ".join(shlex.quote(a) for a in sys.argv[1:])


def source_commit():
    """The commit of the source tree, with "+changes" when a file that can change a flight differs from it
    (anything but docs/ and Markdown)."""
    try:
        head = subprocess.run(["git", "-C", SRC, "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", SRC, "status", "--porcelain", "--untracked-files=no", "--", ".",
                                ":(exclude)docs", ":(exclude)*.md"], capture_output=True, text=True, check=True).stdout.strip()
        return head + ("+changes" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
