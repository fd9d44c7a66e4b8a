#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# check_readme.py must fail on a README that names an option no app has, a make target the
# Makefile lacks and a link to no file, and name each of them; with --run, on a command that
# fails as written.
set -u
python=$1 checker=$2 bin=$3 root=$4
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
printf '%s\n' 'Fly with `apflight-sitl --speed 12 --no-such-option`, then `make no-such-target`;' \
  'see [the manual](docs/no_such_file.md).' > "$dir/README.md"
out=$("$python" "$checker" --bin "$bin" --root "$root" --readme "$dir/README.md")
rc=$?
echo "$out"
[ "$rc" -eq 1 ] || { echo "expected exit 1, got $rc"; exit 1; }
for what in "option --no-such-option" "make target 'no-such-target'" "link docs/no_such_file.md"; do
  grep -qF "$what" <<<"$out" || { echo "not reported: $what"; exit 1; }
done
grep -qF -- "--speed" <<<"$out" && { echo "--speed reported although apflight-sitl has it"; exit 1; }
# --run: a command that fails as written is reported with its exit status.
printf '%s\n' 'Plan with `apflight-plan --scenario no_such_scenario --out t.json`.' > "$dir/README.md"
out=$("$python" "$checker" --bin "$bin" --root "$root" --readme "$dir/README.md" --run)
rc=$?
echo "$out"
[ "$rc" -eq 1 ] || { echo "--run: expected exit 1, got $rc"; exit 1; }
grep -qF 'command `apflight-plan --scenario no_such_scenario --out t.json` exited 2' <<<"$out" ||
  { echo "--run: the failing command is not reported"; exit 1; }
exit 0
