#!/usr/bin/env bash
# make fuzz: runs each libFuzzer target (build/fuzz/bin/fuzz/<target>) for SECONDS of wall
# time at nice FUZZ_NICE (default 10) on its seed corpus tests/fuzz/corpus/<target>/,
# growing a work corpus in build/fuzz/corpus/<target>/. Crash, leak, timeout and
# out-of-memory inputs land in build/fuzz/artifacts/<target>-*.
# FUZZ_JOBS targets run at once (default: the number of cores), each still for SECONDS,
# so the whole run takes about SECONDS x ceil(targets / FUZZ_JOBS). With more jobs than
# idle cores the targets share the CPU: the table's cpu_s column (user + system seconds
# the target really had) says how much fuzzing each one got.
# Prints one line per target (runs, execs/s, CPU seconds, coverage edges, features, work
# corpus size) and exits non-zero when any target failed.
#   tools/fuzz/run.sh BIN_DIR SECONDS TARGET...
set -uo pipefail
bin=${1:?usage: run.sh BIN_DIR SECONDS TARGET...}
seconds=${2:?usage: run.sh BIN_DIR SECONDS TARGET...}
shift 2
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$root/build/fuzz
jobs=${FUZZ_JOBS:-$(nproc)}
level=${FUZZ_NICE:-10}
mkdir -p "$out/artifacts" "$out/logs"

# One target: its libFuzzer log in logs/<t>.log, its CPU time in logs/<t>.cpu, its exit
# status in logs/<t>.rc.
run_one() {
  local t=$1 exe=$bin/$1 seeds=$root/tests/fuzz/corpus/$1 work=$out/corpus/$1 extra=()
  mkdir -p "$work"
  [[ -f $root/tests/fuzz/$t.dict ]] && extra+=("-dict=$root/tests/fuzz/$t.dict")
  /usr/bin/time -f '%U %S' -o "$out/logs/$t.cpu" nice -n "$level" "$exe" -max_total_time="$seconds" -timeout=25 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$out/artifacts/$t-" "${extra[@]}" "$work" "$seeds" \
    >"$out/logs/$t.log" 2>&1
  echo $? >"$out/logs/$t.rc"
}

ran=()
failed=()
for t in "$@"; do
  if [[ ! -x $bin/$t ]]; then
    printf '%-12s missing %s\n' "$t" "$bin/$t"
    failed+=("$t")
    continue
  fi
  rm -f "$out/logs/$t.rc" "$out/logs/$t.cpu"
  while (($(jobs -rp | wc -l) >= jobs)); do wait -n; done
  run_one "$t" &
  ran+=("$t")
done
wait

printf '%-12s %10s %8s %7s %6s %7s %7s  %s\n' target runs exec/s cpu_s cov ft corpus result
for t in "${ran[@]}"; do
  log=$out/logs/$t.log
  rc=$(cat "$out/logs/$t.rc" 2>/dev/null || echo 255)
  runs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$log" | tail -n1)
  eps=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$log" | tail -n1)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -n1 | grep -oE '[0-9]+')
  ft=$(grep -oE 'ft: [0-9]+' "$log" | tail -n1 | grep -oE '[0-9]+')
  cpu=$(awk 'NF == 2 && $1 ~ /^[0-9.]+$/ { printf "%.0f", $1 + $2 }' "$out/logs/$t.cpu" 2>/dev/null)
  files=$(find "$out/corpus/$t" -type f | wc -l)
  result=ok
  if ((rc != 0)); then
    result="FAILED (exit $rc, log $log)"
    failed+=("$t")
  fi
  printf '%-12s %10s %8s %7s %6s %7s %7s  %s\n' "$t" "${runs:-?}" "${eps:-?}" "${cpu:-?}" "${cov:-?}" "${ft:-?}" \
    "$files" "$result"
  if ((rc != 0)); then grep -E 'ERROR|SUMMARY|Test unit written|deadly signal' "$log" | head -n 5 | sed 's/^/    /'; fi
done
if ((${#failed[@]} > 0)); then
  echo "fuzz: failed: ${failed[*]}"
  exit 1
fi
