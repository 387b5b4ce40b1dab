#!/usr/bin/env bash
# rt/keel/master_state: a keel-listen that starts late gets the current master state at
# once (reliable, transient local, keep last 1). With master_state_hz = 0 Keel publishes
# only on change, so after start-up nothing new is sent: a late listener that still gets a
# sample got the one the writer kept for late joiners. Then the 10 Hz default.
source "$(dirname "$0")/dds_lib.sh"
dds_enter_netns "$@"
plan 6
T=$(dds_tmp)

printf '[dds]\nmaster_state_hz = 0\n' >"$T/onchange.toml"
dds_start "$KEEL_BIN/keel" run --config "$T/onchange.toml" --no-realtime --quiet --duration 8 >"$T/run.json" 2>"$T/run.err"
kp=$DDS_PID
# Late by construction, not by a sleep (issue 15 item 22): a first listener sees the start-up
# sample; only then does the late one start, so it joins after the only publication.
"$KEEL_BIN/keel-listen" --topic master_state --count 1 --timeout 30 >"$T/first.jsonl" 2>/dev/null
check "a first listener got the start-up master state (rc=$?)" test -s "$T/first.jsonl"
start=$(date +%s.%N)
"$KEEL_BIN/keel-listen" --topic master_state --count 1 --timeout 4 >"$T/late.jsonl" 2>"$T/listen.err"
rc=$?
took=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN{printf "%.2f", b-a}')
check "late keel-listen --topic master_state --count 1 gets a sample (rc=$rc, ${took}s incl. start-up)" test "$rc" -eq 0
if /usr/bin/python3 - "$T/late.jsonl" <<'PY'
import json, sys
m = json.loads(open(sys.argv[1]).read())
assert m["tick"] < 100, f"tick {m['tick']}: not the start-up sample (published after 2 s?)"
assert len(m["controls"]) == 40 and len(m["holder"]) == 8, m
assert m["holder"][:3] == [0, 0, 0], m["holder"]   # scenario station 0 holds every role at start
assert m["stations"][0]["id"] == 0, m["stations"][0]
PY
then ok "it is the start-up state, kept for late joiners (tick < 100; station 0 holds every role)"; else not_ok "late-joiner sample contents"; cat "$T/late.jsonl"; fi
wait "$kp"
if /usr/bin/python3 - "$T/run.json" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
ms = s["dds"]["topics"]["master_state"]
assert ms["written"] <= 3, ms           # on change only: start-up (and nothing else changed)
assert ms["handed_off"] == s["ticks"], ms  # the arbiter hands one over every tick
assert s["allocs_after_freeze"] == 0, s
PY
then ok "master_state_hz = 0: published on change only; allocs_after_freeze 0"; else not_ok "on-change publication"; tail -1 "$T/run.json"; fi

# Default 10 Hz: 20 samples in about 2 s, 100 ms apart in simulated time.
dds_start "$KEEL_BIN/keel" run --no-realtime --quiet --duration 6 >/dev/null 2>&1
"$KEEL_BIN/keel-listen" --topic master_state --count 20 --timeout 15 >"$T/ten.jsonl" 2>/dev/null
check "20 master states at the default rate" test "$(wc -l <"$T/ten.jsonl")" -eq 20
check "samples 100 ms apart in simulated time (a lagging I/O thread may only stretch a gap to a whole tick count)" /usr/bin/python3 -c '
import json, sys
t = [json.loads(l)["t_sample_ns"] for l in open(sys.argv[1])]
d = [b - a for a, b in zip(t[1:], t[2:])]
exact = sum(1 for x in d if x == 100_000_000)
ok = d and all(x >= 100_000_000 and x % 20_000_000 == 0 for x in d) and exact >= 0.8 * len(d)
print("# gaps (ms):", [x // 1_000_000 for x in d])
sys.exit(0 if ok else 1)' "$T/ten.jsonl"
