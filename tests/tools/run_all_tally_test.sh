#!/usr/bin/env bash
# The tally of tools/test/run_all.sh is honest (issue 15, item 20): it runs a tree of small
# scripts, each with one defect, and checks what it counts. On the old tally a skip was a
# pass, a check that never printed vanished, and a script without a plan passed (now a failure).
set -uo pipefail
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
. "$root/tests/lib/tap.sh"
plan 10
tmp=$(mktemp -d /tmp/keel-tally.XXXXXX)
at_exit 'rm -rf "$tmp"'
mkdir -p "$tmp/bin/tests" "$tmp/t/x"
lib=". '$root/tests/lib/tap.sh'"
script() { printf '#!/usr/bin/env bash\n%s\n%s\n' "$lib" "$2" >"$tmp/t/x/$1_test.sh"; }
script a_good 'plan 2; ok "one"; check "two" true'
script b_skip 'plan 2; ok "one"; skip "not here"'
script c_short 'plan 3; ok "one"; ok "two"; exit 0'        # the third check never printed
script d_noplan 'ok "one"'                                 # no plan at all
script e_fail 'plan 2; ok "one"; nok "two"'
script f_skipall 'skip_all "needs a thing this host lacks"'
script g_python 'plan 2; tap_run /usr/bin/python3 -c "print(\"ok - p1\"); print(\"not ok - p2\")"'
script h_bail 'plan 2; bail "a tool"; ok "never"'
out=$(env -u KEEL_TEST_FILTER -u KEEL_TEST_UNIT_ONLY KEEL_TEST_SCRIPTS="$tmp/t" "$root/tools/test/run_all.sh" "$tmp/bin" 2>&1)
rc=$?
last=$(tail -n 1 <<<"$out")
logs=$(sed -nE "s/.*\(logs in (\/tmp\/keel-test\.[A-Za-z0-9]+)\)$/\1/p" <<<"$out")
[[ -n $logs ]] && at_exit "rm -rf $logs"
line() { grep -E "^x/$1_test.sh " <<<"$out"; }
echo "$out" | sed 's/^/# /'
# a 2 + b 1 + c 2 + d 1 + e 1 + g 1 = 8 passed; b 1 + f 1 skipped; c 1 + d 1 + e 1 + g 1 + h 2 failed
check "the last line counts skips apart: '$last'" test "$last" = "8 passed, 6 failed, 2 skipped"
check "run_all.sh exits non-zero when a check failed" test "$rc" -ne 0
check "a skip is not a pass" grep -q ' 1 ok, 0 not ok, 1 skipped' <<<"$(line b_skip)"
check "a planned check that never printed is a failure" grep -q '1 of 3 planned checks never ran' <<<"$(line c_short)"
check "a script without a plan is one failure, named" grep -q ' 1 ok, 1 not ok, 0 skipped.*NO PLAN' <<<"$(line d_noplan)"
check "a whole-script skip is one skip" grep -q ' 0 ok, 0 not ok, 1 skipped' <<<"$(line f_skipall)"
check "TAP lines printed by a python block are counted (tap_run)" grep -q ' 1 ok, 1 not ok' <<<"$(line g_python)"
check "a missing prerequisite fails every check it stopped" grep -q ' 0 ok, 2 not ok' <<<"$(line h_bail)"
# The script's own exit status: tap.sh's end-of-script check.
bash "$tmp/t/x/c_short_test.sh" >"$tmp/c.out" 2>&1
check "a short script exits non-zero and says so" bash -c "test $? -ne 0 && grep -q '# plan: 3 planned, 2 ran' '$tmp/c.out'"
bash "$tmp/t/x/e_fail_test.sh" >/dev/null 2>&1
check "a script with a failed check exits non-zero" test $? -ne 0
