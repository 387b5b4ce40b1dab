#!/usr/bin/env bash
# A network panel (keel-panel) publishing an authenticated ControlInput for the helm moves
# the rudder; unauthenticated ones (tampered MAC, wrong key, unknown station) are refused
# and counted by crew through the same path as CAN inputs; the ControlInputs are in the
# input log and `keel replay` reproduces the run's state hash.
# Nothing here waits on the wall clock: one panel holds the helm (claim, order, heartbeats)
# from start to finish and is stopped by a signal; every step waits for the condition it
# needs on a DDS topic (master state, vehicle state, health), with a bound; keel run is
# stopped by SIGINT when the checks are done (issue 15, item 22).
source "$(dirname "$0")/dds_lib.sh"
dds_enter_netns "$@"
plan 13
T=$(dds_tmp)
bound_s=60  # the longest any one condition may take (discovery under load included)

"$KEEL_BIN/keel" keygen "$T/keys.toml" --station 2:net-panel --station 3:other >/dev/null
dds_start "$KEEL_BIN/keel" run --crew-keys "$T/keys.toml" --no-realtime --quiet --duration 600 \
  --log "$T/run.keellog" >"$T/run.json" 2>"$T/run.err"
kp=$DDS_PID

panel() { "$KEEL_BIN/keel-panel" --key-file "$T/keys.toml" --wait "$bound_s" "$@"; }
# until TOPIC PYTHON-EXPR: the first sample s of TOPIC for which EXPR holds, printed as JSON
# (keel-listen streams; the reader stops it at the first match).
until_sample() {
  "$KEEL_BIN/keel-listen" --topic "$1" --timeout "$bound_s" 2>/dev/null |
    /usr/bin/python3 -c '
import json, math, sys
for line in sys.stdin:
    s = json.loads(line)
    if eval(sys.argv[1], {"s": s, "math": math}):
        print(line.strip())
        sys.exit(0)
sys.exit(1)' "$2"
  return "${PIPESTATUS[1]}"
}
rudder_deg() { /usr/bin/python3 -c 'import json, math, sys; print("%.6f" % math.degrees(json.loads(sys.stdin.read())["rudder_rad"]))'; }

before=$(until_sample vehicle_state 'True' | rudder_deg)
# Started directly (not through the function): $! must be keel-panel itself, for the signal.
"$KEEL_BIN/keel-panel" --key-file "$T/keys.toml" --wait "$bound_s" --station 2 --claim helmsman --role helmsman \
  --set rudder_deg=10 --heartbeat-for 600 >"$T/p1.jsonl" 2>"$T/p1.err" &
p1=$!
DDS_PIDS+=("$p1")
if until_sample master_state 's["holder"][0] == 2 and s["controls"][0] == 10.0' >"$T/ms1.json"; then
  ok "master state: station 2 holds the helm, rudder_deg = 10"
else
  not_ok "master state with station 2 holding the helm and rudder_deg = 10 within ${bound_s} s"
fi
after=$(until_sample vehicle_state 'math.degrees(s["rudder_rad"]) > 2.0' | rudder_deg)
check "the vehicle's rudder moved: ${before:-?} deg before the order, ${after:-?} deg after (ordered 10)" \
  /usr/bin/python3 -c 'import sys; b, a = float(sys.argv[1]), float(sys.argv[2]); sys.exit(0 if abs(b) < 0.01 and 2.0 <= a <= 10.0001 else 1)' "${before:-nan}" "${after:-nan}"

# Refused: a tampered MAC, a wrong key, an unknown station (station 2's panel stays alive).
panel --station 2 --role helmsman --set rudder_deg=-20 --tamper >/dev/null 2>"$T/t.err"
check "tampered input published" test $? -eq 0
panel --station 2 --key 000102030405060708090a0b0c0d0e0f --role helmsman --set rudder_deg=-20 >/dev/null 2>&1
check "wrong-key input published" test $? -eq 0
panel --station 9 --key 000102030405060708090a0b0c0d0e0f --role helmsman --set rudder_deg=-20 >/dev/null 2>&1
check "unknown-station input published" test $? -eq 0
refused='(lambda r: r.get("crew.bad_mac", 0) >= 2 and r.get("crew.unknown_station", 0) >= 1)({x["reason"]: x["count"] for x in s["refusals"]})'
until_sample health "$refused" >"$T/health.json"
check "health topic reports the refusals (crew.bad_mac 2, crew.unknown_station 1)" test -s "$T/health.json"
until_sample master_state 'True' >"$T/ms2.json"
check "after the refused inputs the rudder order is still 10 and station 2 still holds the helm" /usr/bin/python3 -c '
import json, sys; m = json.loads(open(sys.argv[1]).read()); sys.exit(not (m["controls"][0] == 10.0 and m["holder"][0] == 2))' "$T/ms2.json"
kill -INT "$p1"
check "authenticated panel: claim, rudder order and heartbeats sent and acknowledged" wait "$p1"
kill -INT "$kp"
wait "$kp"
check "keel run stops on SIGINT and exits 0" test $? -eq 0
if /usr/bin/python3 - "$T/run.json" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
rej = s["rejected"]
assert rej.get("crew.bad_mac") == 2, rej          # tampered + wrong key
assert rej.get("crew.unknown_station") == 1, rej
assert s["allocs_after_freeze"] == 0, s
assert s["dds"]["control_delivered"] == s["dds"]["control_received"] >= 5, s["dds"]
PY
then ok "summary: crew.bad_mac 2, crew.unknown_station 1, every ControlInput delivered, allocs_after_freeze 0"
else not_ok "summary counts"; tail -1 "$T/run.json"; fi
grep -q 'refused (crew.bad_mac)' "$T/run.err" && ok "the refusal is reported with its reason" || not_ok "refusal report on stderr"

# The ControlInputs are inputs like any other: logged, and the replay reproduces the run.
"$KEEL_BIN/keel" replay --quiet "$T/run.keellog" >"$T/replay.json" 2>"$T/replay.err"
check "keel replay of the run's log succeeds (rc=$?)" test $? -eq 0
check "replay reproduces the state hash" /usr/bin/python3 -c '
import json, sys
a = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
b = json.loads(open(sys.argv[2]).read().strip().splitlines()[-1])
sys.exit(0 if a["state_hash"] == b["state_hash"] and a["rejected"] == b["rejected"] and "dds" not in b else 1)' "$T/run.json" "$T/replay.json"
