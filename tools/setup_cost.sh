#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# What a set-up profile costs a fresh Debian 12 machine: the packages apt would add to a base
# system for `tools/setup.sh PROFILE`, their download and installed size (apt's Size and
# Installed-Size). Installs nothing.
#
#   tools/setup_cost.sh flight|test
#
# The base system: this machine's installed packages of Priority required or important and
# their dependencies (about what debootstrap --variant=minbase and the debian:12 image hold),
# given to apt's resolver as its dpkg status (apt-get -s, --no-install-recommends, as setup.sh).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
profile="${1:?usage: tools/setup_cost.sh flight|test}"
mapfile -t wanted < <(APFLIGHT_SETUP_LIST=1 bash "$top/tools/setup.sh" "$profile")
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

/usr/bin/python3 - "$tmp/status" <<'PY'
import re, sys
stanzas, provides = {}, {}
for st in open("/var/lib/dpkg/status", encoding="utf-8").read().split("\n\n"):
    if "Status: install ok installed" not in st:
        continue
    if not re.search(r"^Architecture: (amd64|all)$", st, re.M):
        continue
    name = re.search(r"^Package: (\S+)", st, re.M).group(1)
    stanzas[name] = st.strip()
    m = re.search(r"^Provides: (.*)$", st, re.M)
    for p in (m.group(1).split(",") if m else []):
        provides.setdefault(p.strip().split()[0], name)

def depends(st):
    for key in ("Depends", "Pre-Depends"):
        m = re.search(r"^%s: (.*)$" % key, st, re.M)
        for dep in (m.group(1).split(",") if m else []):
            for alt in (a.strip().split()[0].split(":")[0] for a in dep.split("|")):
                hit = alt if alt in stanzas else provides.get(alt)
                if hit:
                    yield hit
                    break

pending = [n for n, st in stanzas.items() if re.search(r"^Priority: (required|important)$", st, re.M)]
base = set()
while pending:
    n = pending.pop()
    if n not in base:
        base.add(n)
        pending.extend(depends(stanzas[n]))
with open(sys.argv[1], "w", encoding="utf-8") as f:
    f.write("\n\n".join(stanzas[n] for n in sorted(base)) + "\n\n")
PY

mapfile -t added < <(apt-get -s -qq -o Dir::State::status="$tmp/status" install \
  --no-install-recommends "${wanted[@]}" | awk '/^Inst /{print $2}')
apt-cache show --no-all-versions "${added[@]}" libsundials-dev |
  awk -v n="${#added[@]}" -v profile="$profile" '
    /^Package:/ {pkg = $2}
    /^Size:/ {if (pkg == "libsundials-dev") sundials = $2; else dl += $2}
    /^Installed-Size:/ {if (pkg != "libsundials-dev") inst += $2}
    END {printf "%s: %d packages, download %.0f MB, installed %.0f MB (+ libsundials-dev .deb %.1f MB, unpacked into build/deps)\n",
                profile, n, dl / 1e6, inst / 1e3, sundials / 1e6}'
