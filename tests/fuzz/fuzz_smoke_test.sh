#!/usr/bin/env bash
# The libFuzzer targets (tools/fuzz/*.cc, built by `make fuzz-build` into build/fuzz),
# briefly, on their seed corpora (tests/fuzz/corpus/<target>/), two checks each:
#  1. every seed and regression input (regress-*: a crash once found, now fixed) replays
#     without a sanitizer report or broken invariant;
#  2. a short fuzzing run (FUZZ_SMOKE_SECONDS, default 4, seeded, at nice 10) from the seeds
#     finds nothing, and really ran: more executions than seeds.
# Time bounds are wide (libFuzzer's own -max_total_time, a 25 s per-input timeout, and a
# 150 s cap per run), so the checks hold under load; the whole script takes about a
# minute on an idle two-core machine.
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
bin=${KEEL_FUZZ_BIN:-$root/build/fuzz/bin/fuzz}
seconds=${FUZZ_SMOKE_SECONDS:-4}
mapfile -t targets < <(cd "$root/tools/fuzz" && ls -- *.cc | sed 's/\.cc$//' | sort)
plan $((2 * ${#targets[@]}))
tmp=$(mktemp -d /tmp/keel-fuzz-smoke.XXXXXX)
at_exit 'rm -rf "$tmp"'

for t in "${targets[@]}"; do
  exe=$bin/$t
  seeds=$root/tests/fuzz/corpus/$t
  mapfile -t files < <(find "$seeds" -type f 2>/dev/null | sort)
  if [[ ! -x $exe ]]; then
    nok "$t: $exe is built (make fuzz-build)"
    nok "$t: fuzzing run (not built)"
    continue
  fi
  if ((${#files[@]} == 0)); then
    nok "$t: seed corpus $seeds is empty"
    nok "$t: fuzzing run (no seeds)"
    continue
  fi
  log=$tmp/$t.replay.log
  if timeout 150 nice -n 10 "$exe" -timeout=25 -rss_limit_mb=2048 "${files[@]}" >"$log" 2>&1 &&
    (($(grep -c '^Executed ' "$log") == ${#files[@]})); then
    ok "$t: all ${#files[@]} seed and regression inputs replay cleanly"
  else
    nok "$t: all ${#files[@]} seed and regression inputs replay cleanly"
    grep -E 'ERROR|SUMMARY|Running:|#[0-9]+ ' "$log" | tail -n 12 | sed 's/^/# /'
  fi
  log=$tmp/$t.fuzz.log
  mkdir -p "$tmp/$t"
  dict=()
  [[ -f $root/tests/fuzz/$t.dict ]] && dict=("-dict=$root/tests/fuzz/$t.dict")
  timeout 150 nice -n 10 "$exe" -seed=1 -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$tmp/$t-" "${dict[@]}" "$tmp/$t" "$seeds" >"$log" 2>&1
  rc=$?
  runs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$log" | tail -n1)
  if ((rc == 0)) && ((${runs:-0} > ${#files[@]})); then
    ok "$t: ${seconds}s of fuzzing from the seeds finds nothing (${runs} runs)"
  else
    nok "$t: ${seconds}s of fuzzing from the seeds finds nothing (exit $rc, ${runs:-no} runs)"
    grep -E 'ERROR|SUMMARY|Test unit written|deadly signal|#[0-9]+ ' "$log" | tail -n 12 | sed 's/^/# /'
  fi
done
