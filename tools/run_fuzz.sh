#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Fuzzes every target of a sanitizer build for a bounded time: tools/run_fuzz.sh BUILD_DIR SECONDS [JOBS]
# Targets and seed corpora come from BUILD_DIR/fuzz_targets.txt (apflight_fuzz in cmake/). New
# inputs go to BUILD_DIR/fuzz/corpus/<name> (the committed seeds are only read); a crash leaves
# its input in BUILD_DIR/fuzz/artifacts/ and fails the run. Runs JOBS targets at a time.
set -uo pipefail
build="${1:?usage: run_fuzz.sh BUILD_DIR SECONDS [JOBS]}"
seconds="${2:-30}"
jobs="${3:-$(nproc)}"
list="$build/fuzz_targets.txt"
[ -s "$list" ] || { echo "run_fuzz: no fuzz targets in $list" >&2; exit 2; }
mkdir -p "$build/fuzz/artifacts" "$build/fuzz/logs"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"

run_one() {
  local name="$1" seeds="$2"
  local corpus="$build/fuzz/corpus/$name" log="$build/fuzz/logs/$name.log"
  mkdir -p "$corpus"
  "$build/fuzz/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=1024 -print_final_stats=1 \
    -artifact_prefix="$build/fuzz/artifacts/$name-" "$corpus" "$seeds" >"$log" 2>&1
  local rc=$?
  local execs
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
  if [ $rc -eq 0 ]; then
    printf '  %-16s ok      %10s runs in %ss, corpus %s\n' "$name" "${execs:-?}" "$seconds" "$(ls "$corpus" | wc -l)"
  else
    printf '  %-16s FAILED  (exit %d), see %s\n' "$name" "$rc" "$log"
    grep -m3 -E 'ERROR|runtime error|SUMMARY|Test unit written' "$log" | sed 's/^/      /'
  fi
  return $rc
}

echo "run_fuzz: $(wc -l <"$list") targets, ${seconds}s each, $jobs at a time"
failed=0
pids=()
while read -r name seeds; do
  [ -n "$name" ] || continue
  run_one "$name" "$seeds" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || failed=1
    pids=("${pids[@]:1}")
  fi
done <"$list"
for p in "${pids[@]}"; do wait "$p" || failed=1; done
exit $failed
