#!/usr/bin/env bash
# Triggered (`when`) scenario orders that press an event (periscope_mark, torpedo_fire,
# solution_send, ...) act exactly once each, and the next such order acts again: the
# event is released one tick after the order fired (kernel/triggered_source.hpp), as a
# timed order's is (app/topology.cpp) and a console's button is. The scenario
# tests/app/scenarios/triggered-events.toml carries the expectations (keel batch --check):
# four mast-down marks refused once each (one timed, three triggered, the last due in the
# tick right after the one before), two marks made with the mast raised. Then the input
# log of that run replays to the same state hash (the releases are logged inputs).
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
bin=${KEEL_BIN:-$root/build/bin}
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 4
tmp=$(mktemp -d /tmp/keel-triggered.XXXXXX)
at_exit 'rm -rf "$tmp"'
sc=$root/tests/app/scenarios/triggered-events.toml

(cd "$root" && "$bin/keel" batch --scenario "$sc" --check --quiet --log "$tmp/run.log") >"$tmp/out" 2>"$tmp/err"
rc=$?
grep -v '^{' "$tmp/out" | sed 's/^/# /'
check "keel batch --check $(basename "$sc") exits 0: every expectation holds (rc=$rc)" test "$rc" -eq 0
tap_run /usr/bin/python3 - "$tmp/out" <<'PY'
import json, sys
s = json.loads([l for l in open(sys.argv[1]) if l.startswith("{")][-1])
refused = s["sensors"]["mark_refusals"]["periscope.mast_not_raised"]
marks = s["sensors"]["marks"]
print("# marks made %d, refused (mast not raised) %d; the summary's periscope_mark now %s" % (
    marks, refused, s["crew"]["controls"]["periscope_mark"]))
print(("ok" if refused == 4 and marks == 2 else "not ok") + " - 6 event orders, 6 rising edges: 4 refused, 2 made")
print(("ok" if s["crew"]["controls"]["periscope_mark"] == 0.0 else "not ok") + " - the event is released at the end (periscope_mark 0)")
PY
(cd "$root" && "$bin/keel" replay "$tmp/run.log" --quiet) >"$tmp/replay" 2>"$tmp/replay.err"
rc=$?
a=$(/usr/bin/python3 -c 'import json,sys; print([json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")][-1]["state_hash"])' "$tmp/out" 2>/dev/null)
b=$(/usr/bin/python3 -c 'import json,sys; print([json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")][-1]["state_hash"])' "$tmp/replay" 2>/dev/null)
check "keel replay of the run gives its state hash ($a = $b, rc=$rc)" test "$rc" -eq 0 -a -n "$a" -a "$a" = "$b"
