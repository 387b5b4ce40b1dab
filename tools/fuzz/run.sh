#!/usr/bin/env bash
# make fuzz: runs each libFuzzer target (build/fuzz/bin/fuzz/<target>) for SECONDS at
# nice 10 on its seed corpus tests/fuzz/corpus/<target>/, growing a work corpus in
# build/fuzz/corpus/<target>/. Crash, leak, timeout and out-of-memory inputs land in
# build/fuzz/artifacts/<target>-*. Prints one line per target (runs, execs/s, coverage
# edges, features, work corpus size) and exits non-zero when any target failed.
#   tools/fuzz/run.sh BIN_DIR SECONDS TARGET...
set -uo pipefail
bin=${1:?usage: run.sh BIN_DIR SECONDS TARGET...}
seconds=${2:?usage: run.sh BIN_DIR SECONDS TARGET...}
shift 2
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$root/build/fuzz
mkdir -p "$out/artifacts" "$out/logs"
failed=()
printf '%-12s %10s %8s %6s %7s %7s  %s\n' target runs exec/s cov ft corpus result
for t in "$@"; do
  exe=$bin/$t
  if [[ ! -x $exe ]]; then
    printf '%-12s missing %s\n' "$t" "$exe"
    failed+=("$t")
    continue
  fi
  seeds=$root/tests/fuzz/corpus/$t
  work=$out/corpus/$t
  mkdir -p "$work"
  log=$out/logs/$t.log
  extra=()
  [[ -f $root/tests/fuzz/$t.dict ]] && extra+=("-dict=$root/tests/fuzz/$t.dict")
  nice -n 10 "$exe" -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$out/artifacts/$t-" "${extra[@]}" "$work" "$seeds" >"$log" 2>&1
  rc=$?
  runs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$log" | tail -n1)
  eps=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$log" | tail -n1)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -n1 | grep -oE '[0-9]+')
  ft=$(grep -oE 'ft: [0-9]+' "$log" | tail -n1 | grep -oE '[0-9]+')
  files=$(find "$work" -type f | wc -l)
  result=ok
  if ((rc != 0)); then
    result="FAILED (exit $rc, log $log)"
    failed+=("$t")
  fi
  printf '%-12s %10s %8s %6s %7s %7s  %s\n' "$t" "${runs:-?}" "${eps:-?}" "${cov:-?}" "${ft:-?}" "$files" "$result"
  if ((rc != 0)); then grep -E 'ERROR|SUMMARY|Test unit written|deadly signal' "$log" | head -n 5 | sed 's/^/    /'; fi
done
if ((${#failed[@]} > 0)); then
  echo "fuzz: failed: ${failed[*]}"
  exit 1
fi
