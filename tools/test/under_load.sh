#!/usr/bin/env bash
# make test-under-load: the whole suite (tools/test/run_all.sh) with CPU hogs running, as
# on a busy CI machine or a developer's laptop building in the background. Tests must wait
# on conditions, never on wall-clock sleeps, so they pass like this.
#   KEEL_LOAD_HOGS=2     CPU hogs (busy loops at normal priority)
#   KEEL_LOAD_REPEAT=3   runs of the suite, one after the other
#   KEEL_LOAD_PIN=1      pin hog i to CPU i mod nproc (taskset), so they cannot share one core
# The hogs are killed when this script ends, however it ends (a failed run, SIGINT, SIGTERM).
# KEEL_TEST_FILTER and KEEL_TEST_UNIT_ONLY select tests as for make test. The last line is
# "N passed, N failed" over every run (", N skipped" when any were); exit 1 if any failed.
set -uo pipefail
bin=${1:?usage: under_load.sh BIN_DIR}
here=$(cd "$(dirname "$0")" && pwd)
hogs=${KEEL_LOAD_HOGS:-2}
repeat=${KEEL_LOAD_REPEAT:-3}
pids=()
stop_hogs() {
  local p
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
}
trap stop_hogs EXIT  # bash runs it on SIGINT and SIGTERM too (no INT/TERM trap: that would wait for run_all)
ncpu=$(nproc)
for ((i = 0; i < hogs; i++)); do
  if [[ ${KEEL_LOAD_PIN:-0} == 1 ]] && command -v taskset >/dev/null; then
    taskset -c $((i % ncpu)) bash -c 'while :; do :; done' &
  else
    bash -c 'while :; do :; done' &
  fi
  pids+=($!)
done
echo "# under load: $hogs CPU hogs (pids ${pids[*]}), $repeat runs, load average $(cut -d' ' -f1-3 /proc/loadavg)"
passed=0 failed=0 skipped=0
for ((r = 1; r <= repeat; r++)); do
  echo "# run $r of $repeat"
  # The run's lines to stderr through the inherited descriptor (tee /dev/stderr would reopen
  # it: with stderr a log file, O_TRUNC cut the log at every run), its tally from a copy.
  out=$(mktemp)
  "$here/run_all.sh" "$bin" | tee "$out" >&2
  last=$(tail -n 1 "$out")
  rm -f "$out"
  read -r p f s < <(sed -nE 's/^([0-9]+) passed, ([0-9]+) failed(, ([0-9]+) skipped)?$/\1 \2 \4/p' <<<"$last")
  if [[ -z ${p:-} ]]; then
    echo "# run $r: no tally line ('$last')"
    failed=$((failed + 1))
    continue
  fi
  echo "# run $r: $last (load average $(cut -d' ' -f1-3 /proc/loadavg))"
  passed=$((passed + p)) failed=$((failed + f)) skipped=$((skipped + ${s:-0}))
done
if ((skipped > 0)); then
  echo "$passed passed, $failed failed, $skipped skipped"
else
  echo "$passed passed, $failed failed"
fi
((failed == 0))
