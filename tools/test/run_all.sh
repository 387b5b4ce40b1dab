#!/usr/bin/env bash
# Runs every test and prints, as its last line, "N passed, N failed" (", N skipped" when
# any check was skipped: a skip is never a pass).
#  - CppUTest runners $BIN/tests/*_tests: counted test by test from their summary line
#    (IGNORE_TEST counts as skipped).
#  - Integration scripts tests/*/*_test.sh (tests/lib/tap.sh): a plan line "1..N" first, then
#    TAP lines "ok - what" / "not ok - what"; "ok - ... # SKIP why" is a skip. A planned
#    check that never printed is a failure, a script without a plan is one failure, a
#    script with more checks than planned is one failure, "1..0 # SKIP why" skips the
#    whole script, and a script that exits non-zero without another failure counts as one.
# KEEL_TEST_UNIT_ONLY=1 skips the scripts. KEEL_TEST_FILTER=regex selects runners/scripts by name.
# KEEL_TEST_SCRIPTS=DIR looks for the scripts under DIR instead of tests/ (the tally's own test).
set -uo pipefail
bin=${1:?usage: run_all.sh BIN_DIR}
root=$(cd "$(dirname "$0")/../.." && pwd)
export KEEL_BIN=${KEEL_BIN:-$(cd "$bin" && pwd)}
export KEEL_ROOT=$root
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds-loopback.xml}
passed=0
failed=0
skipped=0
failures=()
unplanned=()
filter=${KEEL_TEST_FILTER:-.}
logdir=$(mktemp -d /tmp/keel-test.XXXXXX)
scripts_dir=${KEEL_TEST_SCRIPTS:-$root/tests}

for runner in "$bin"/tests/*_tests; do
  [[ -x $runner ]] || continue
  name=$(basename "$runner")
  [[ $name =~ $filter ]] || continue
  log=$logdir/$name.log
  start=$(date +%s.%N)
  (cd "$root" && "$runner") </dev/null >"$log" 2>&1
  rc=$?
  summary=$(grep -E '^(OK|Errors) \(' "$log" | tail -n 1)
  ran=$(sed -nE 's/.* ([0-9]+) ran.*/\1/p' <<<"$summary")
  fails=$(sed -nE 's/^Errors \(([0-9]+) failures?.*/\1/p' <<<"$summary")
  ignored=$(sed -nE 's/.* ([0-9]+) ignored.*/\1/p' <<<"$summary")
  ran=${ran:-0}
  fails=${fails:-0}
  skipped=$((skipped + ${ignored:-0}))
  if [[ -z $summary ]] || { ((rc != 0)) && ((fails == 0)); }; then
    fails=$((fails + 1))  # crashed or exited non-zero without reporting a failure
  fi
  passed=$((passed + ran - (fails > ran ? ran : fails)))
  failed=$((failed + fails))
  printf '%-28s %4d ran, %d failed (%.1fs)\n' "$name" "$ran" "$fails" "$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN{print b-a}')"
  if ((fails > 0)); then
    failures+=("$name")
    grep -vE '^\.+$' "$log" | tail -n 40 | sed 's/^/    /'
  fi
done

if [[ -z ${KEEL_TEST_UNIT_ONLY:-} ]]; then
  while IFS= read -r script; do
    name=${script#"$scripts_dir"/}
    [[ $name =~ $filter ]] || continue
    log=$logdir/$(tr / _ <<<"$name").log
    start=$(date +%s.%N)
    (cd "$root" && bash "$script") </dev/null >"$log" 2>&1
    rc=$?
    ok=$(grep -cE '^ok( |$)' "$log")
    skip=$(grep -cE '^ok( |$).*# *SKIP' "$log")
    nok=$(grep -cE '^not ok( |$)' "$log")
    planline=$(grep -m1 -E '^1\.\.[0-9]+' "$log")
    planned=$(sed -nE 's/^1\.\.([0-9]+).*/\1/p' <<<"$planline")
    note=
    if [[ -z $planline ]]; then
      # Without a plan a check that never printed goes unseen: one failure.
      note="NO PLAN: add 'plan N' (tests/lib/tap.sh)"; unplanned+=("$name"); nok=$((nok + 1))
    elif [[ $planline =~ ^1\.\.0\ *#\ *SKIP ]] && ((ok + nok == 0)); then
      skip=1; note="skipped: ${planline#*SKIP}"
    elif ((ok + nok < planned)); then
      missing=$((planned - ok - nok))
      nok=$((nok + missing)); note="$missing of $planned planned checks never ran"
    elif ((ok + nok > planned)); then
      note="$((ok + nok)) checks, $planned planned"; nok=$((nok + 1))
    fi
    if ((rc != 0 && nok == 0)); then nok=1; note="exit $rc"; fi
    passed=$((passed + ok - (skip > ok ? ok : skip)))
    skipped=$((skipped + skip))
    failed=$((failed + nok))
    printf '%-28s %4d ok, %d not ok, %d skipped (%.1fs)%s\n' "$name" "$((ok - (skip > ok ? ok : skip)))" "$nok" "$skip" \
      "$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN{print b-a}')" "${note:+ [$note]}"
    if ((nok > 0)); then
      failures+=("$name")
      tail -n 40 "$log" | sed 's/^/    /'
    fi
  done < <(find "$scripts_dir" -name '*_test.sh' -type f | sort)
fi

if ((${#unplanned[@]} > 0)); then
  echo "scripts without a plan (a check that never prints goes unseen): ${unplanned[*]}"
fi
if ((${#failures[@]} > 0)); then
  echo "failing: ${failures[*]} (logs in $logdir)"
else
  rm -rf "$logdir"
fi
if ((skipped > 0)); then
  echo "$passed passed, $failed failed, $skipped skipped"
else
  echo "$passed passed, $failed failed"
fi
((failed == 0))
