#!/usr/bin/env bash
# tools/test/under_load.sh (make test-under-load): runs the suite KEEL_LOAD_REPEAT times with
# KEEL_LOAD_HOGS CPU hogs, adds up the tallies, fails when any run failed, and kills its hogs
# however it ends: a clean end, a failed run, or a SIGTERM in the middle of a run (issue 15
# item 22). Runs a copy of the script beside a fake run_all.sh, so it costs seconds, not
# the suite.
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 7
: "${KEEL_ROOT:=$(cd "$(dirname "$0")/../.." && pwd)}"
tmp=$(mktemp -d /tmp/keel-under-load.XXXXXX)
at_exit 'rm -rf "$tmp"'
cp "$KEEL_ROOT/tools/test/under_load.sh" "$tmp/under_load.sh"
hogs_gone() {  # hogs_gone OUTPUT: every pid the script said it started is gone (bounded wait)
  local pids p i
  pids=$(sed -n 's/^# under load: .*(pids \([0-9 ]*\)).*/\1/p' "$1")
  [[ -n $pids ]] || return 1
  for p in $pids; do
    for ((i = 0; i < 100; i++)); do kill -0 "$p" 2>/dev/null || break; sleep 0.05; done
    kill -0 "$p" 2>/dev/null && return 1
  done
  return 0
}

# A fake suite: its tally line comes from FAKE_TALLY; FAKE_BLOCK makes it wait to be killed.
cat >"$tmp/run_all.sh" <<'SH'
#!/usr/bin/env bash
echo "# fake run_all (filter ${KEEL_TEST_FILTER:-none})"
if [[ -n ${FAKE_BLOCK:-} ]]; then echo $$ >"$FAKE_BLOCK"; exec sleep 60; fi
echo "$FAKE_TALLY"
SH
chmod +x "$tmp/run_all.sh"

FAKE_TALLY="5 passed, 0 failed" KEEL_LOAD_REPEAT=3 KEEL_LOAD_HOGS=2 "$tmp/under_load.sh" /nonexistent >"$tmp/ok.out" 2>/dev/null
rc=$?
check "three clean runs add up: '$(tail -1 "$tmp/ok.out")', exit $rc" \
  test "$rc" -eq 0 -a "$(tail -1 "$tmp/ok.out")" = "15 passed, 0 failed" -a "$(grep -c '^# run [123] of 3$' "$tmp/ok.out")" -eq 3
check "two hogs were started and are gone after a clean end" \
  bash -c "grep -q '^# under load: 2 CPU hogs' '$tmp/ok.out' && $(declare -f hogs_gone); hogs_gone '$tmp/ok.out'"

# One log for stdout and stderr: every run's lines are kept (tee /dev/stderr reopened the
# log with O_TRUNC and cut it at every run).
FAKE_TALLY="5 passed, 0 failed" KEEL_LOAD_REPEAT=3 KEEL_LOAD_HOGS=1 "$tmp/under_load.sh" /nonexistent >"$tmp/both.log" 2>&1
check "stdout and stderr in one log keep all three runs ($(tr -d '\0' <"$tmp/both.log" | grep -c '^# fake run_all') fake suites, $(tr -d '\0' <"$tmp/both.log" | grep -c '^# run [123]: 5 passed') tallies)" \
  test "$(grep -c '^# fake run_all' "$tmp/both.log")" -eq 3 -a "$(grep -c '^# run [123]: 5 passed' "$tmp/both.log")" -eq 3 \
  -a "$(tail -1 "$tmp/both.log")" = "15 passed, 0 failed"

FAKE_TALLY="4 passed, 1 failed, 2 skipped" KEEL_LOAD_REPEAT=2 KEEL_LOAD_PIN=1 "$tmp/under_load.sh" /nonexistent >"$tmp/fail.out" 2>/dev/null
rc=$?
check "a failed run fails the whole: '$(tail -1 "$tmp/fail.out")', exit $rc" \
  test "$rc" -eq 1 -a "$(tail -1 "$tmp/fail.out")" = "8 passed, 2 failed, 4 skipped"
check "the hogs are gone after a failure (pinned with KEEL_LOAD_PIN=1)" \
  bash -c "$(declare -f hogs_gone); hogs_gone '$tmp/fail.out'"

FAKE_BLOCK="$tmp/blocked.pid" KEEL_LOAD_REPEAT=3 "$tmp/under_load.sh" /nonexistent >"$tmp/term.out" 2>/dev/null &
ul=$!
for ((i = 0; i < 200; i++)); do [[ -s $tmp/blocked.pid ]] && break; sleep 0.05; done  # wait: run 1 has started
kill -TERM "$ul"
wait "$ul"
rc=$?
kill "$(cat "$tmp/blocked.pid" 2>/dev/null)" 2>/dev/null
check "SIGTERM in the middle of run 1 ends it (exit $rc)" test "$rc" -ne 0 -a -s "$tmp/blocked.pid"
check "the hogs are gone after SIGTERM" bash -c "$(declare -f hogs_gone); hogs_gone '$tmp/term.out'"
