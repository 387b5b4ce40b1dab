#!/usr/bin/env bash
# Issue 15, item 11: error frames from a cannelloni peer describe the peer's bus, and nothing
# authenticates them. A peer (or anyone who can forge its datagrams) injecting bus-off error
# frames must not raise Keel's bus-off alarm nor pause its sending: the frames are counted
# and shown to the consoles as the advisory MsCrew remote_bus_state with its reason, and the
# run replays to the same state hash (the advisory flag is in the input log).
# On main before the fix: bus_off_events 1, the port in bus-off, MsCrew bus_state 3.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 11
. "$here/can_lib.sh"
tmp=$(mktemp -d /tmp/keel-cannelloni-bus.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
[[ -n ${KEEL_KEEP_TMP:-} ]] || at_exit cleanup

cfg=$(can_test_config "$tmp")
"$KEEL_BIN/keel" keygen "$tmp/keys.toml" --station 1:helm-console >/dev/null || bail "keel keygen"
{
  echo "0 Heartbeat 1 console_kind=helm"
  echo "50 RoleRequest 1 role=helmsman request=claim"
  for ((t = 100; t <= 3000; t += 100)); do echo "$t Heartbeat 1 console_kind=helm roles_held=1"; done
  # Forged error frames (CAN_ERR_BUSOFF, then controller error-passive) between the heartbeats.
  for t in 505 1005 1505; do echo "$t raw=20000040#0000000000000000"; done
  echo "2005 raw=20000004#0020000000000000"
} | sort -s -n -k1,1 >"$tmp/script.txt"
"$KEEL_BIN/keel-cantool" log --key-file "$tmp/keys.toml" --iface cannelloni <"$tmp/script.txt" >"$tmp/frames.log"
check "keel-cantool log built $(wc -l <"$tmp/frames.log") frames (4 of them error frames)" \
  test "$(grep -c '#' "$tmp/frames.log")" -eq 36

pk=$(free_udp_port)
pt=$(free_udp_port)
while [[ $pt == "$pk" ]]; do pt=$(free_udp_port); done
"$KEEL_BIN/keel" run --config "$cfg" --no-realtime --quiet --crew-keys "$tmp/keys.toml" --duration 5 \
  --can "cannelloni:127.0.0.1:$pt:$pk" --log "$tmp/input.log" --can-log "$tmp/can.log" >"$tmp/summary.json" 2>"$tmp/keel.err" &
keel_pid=$!
pids+=("$keel_pid")
# Wait (bounded) for the bus to be open: a condition, not a fixed sleep.
for ((i = 0; i < 600; i++)); do
  grep -q "keel: can on" "$tmp/keel.err" 2>/dev/null && break
  kill -0 "$keel_pid" 2>/dev/null || break
  sleep 0.05
done
grep -q "keel: can on" "$tmp/keel.err" || bail "keel run --can cannelloni did not open its bus: $(tail -3 "$tmp/keel.err")"
"$KEEL_BIN/keel-cantool" play --can "cannelloni:127.0.0.1:$pk:$pt" "$tmp/frames.log" --record "$tmp/rec.log" \
  --linger 1.5 2>"$tmp/play.err"
check "keel-cantool play sent every frame ($(tail -1 "$tmp/play.err"))" grep -q "sent \([0-9]*\) of \1 frames" "$tmp/play.err"
wait "$keel_pid"
rc=$?
check "keel run exited 0 (rc $rc)" test "$rc" -eq 0
s=$tmp/summary.json
json_get "$s" 'd["ticks"]' >/dev/null 2>&1 || bail "keel run printed no JSON summary: $(tail -5 "$tmp/keel.err")"

check "no bus-off alarm from the peer's error frames: can.bus_off_events $(json_get "$s" 'd["can"]["bus_off_events"]'), bus_state $(json_get "$s" 'd["can"]["bus_state"]')" \
  test "$(json_get "$s" 'd["can"]["bus_off_events"]')" = 0 -a "$(json_get "$s" 'd["can"]["bus_state"]')" = active
check "Keel's port never went bus-off (bus.bus_off $(json_get "$s" 'd["can"]["bus"]["bus_off"]'), state $(json_get "$s" 'd["can"]["bus"]["state"]'))" \
  test "$(json_get "$s" 'd["can"]["bus"]["bus_off"]')" = 0 -a "$(json_get "$s" 'd["can"]["bus"]["state"]')" = active
check "the remote bus state is counted as advisory: $(json_get "$s" 'd["can"].get("remote_bus")' 2>/dev/null)" \
  /usr/bin/python3 - "$s" <<'PY'
import json, sys
d = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
r = d["can"]["remote_bus"]
b = d["can"]["bus"]
sys.exit(0 if r["advisory"] and r["error_frames"] == 4 and r["bus_off_reports"] >= 1 and r["reason"] == "controller"
         and b["rx_remote_error_frames"] == 4 and b["remote_bus_off"] >= 1 and b["rx_error_frames"] == 0 else 1)
PY

can_decode "$tmp/rec.log" >"$tmp/rec.jsonl"
/usr/bin/python3 - "$tmp/rec.jsonl" >"$tmp/verdict.txt" <<'PY'
import json, sys
fr = [json.loads(l) for l in open(sys.argv[1])]
crew = [f for f in fr if f["name"] == "MsCrew"]
ts = [f["t"] for f in crew]
gap = max((b - a for a, b in zip(ts, ts[1:])), default=99.0)
print("ms_crew", len(crew))
print("local_bus_off", sum(1 for f in crew if f["signals"]["bus_state"] == 3))
print("remote_bus_off", sum(1 for f in crew if f["signals"].get("remote_bus_state") == 3))
print("remote_reason_bus_off", sum(1 for f in crew if f["signals"].get("remote_bus_reason") == 1))
print("helm1", sum(1 for f in crew if f["signals"]["helm_holder"] == 1))
print("max_gap_s %.3f" % gap)
PY
get() { awk -v k="$1" '$1 == k {print $2}' "$tmp/verdict.txt"; }
check "MsCrew never shows Keel's bus as bus-off ($(get local_bus_off) of $(get ms_crew) frames)" \
  test "$(get ms_crew)" -gt 20 -a "$(get local_bus_off)" = 0
check "MsCrew shows the remote bus-off as advisory remote_bus_state with its reason ($(get remote_bus_off) frames, reason bus_off in $(get remote_reason_bus_off))" \
  test "$(get remote_bus_off)" -gt 0 -a "$(get remote_reason_bus_off)" -gt 0
check "the master state kept coming through the injection (largest MsCrew gap $(get max_gap_s) s) and station 1 holds the helm ($(get helm1) frames)" \
  /usr/bin/python3 -c "import sys; sys.exit(0 if $(get max_gap_s) <= 0.5 and $(get helm1) > 0 else 1)"

# --can-log keeps them advisory: each error frame logged with Keel's "bridged" marker (on
# main before the fix they were logged as the local bus's own), and the log reads back.
# (an 8-digit id from 2: CAN_ERR_FLAG, an error frame)
bridged=$(grep -cE '^\([0-9.]+\) [^ ]+ 2[0-9A-F]{7}#[0-9A-F]* bridged$' "$tmp/can.log")
local_err=$(grep -cE '^\([0-9.]+\) [^ ]+ 2[0-9A-F]{7}#[0-9A-F]*$' "$tmp/can.log")
check "--can-log: the peer's 4 error frames logged as bridged ($bridged), none as local ($local_err), and the log reads back" \
  bash -c '[[ $1 == 4 && $2 == 0 ]] && "$3/keel-cantool" play --can inproc "$4" 2>/dev/null' _ "$bridged" "$local_err" "$KEEL_BIN" "$tmp/can.log"

"$KEEL_BIN/keel" replay --quiet "$tmp/input.log" >"$tmp/replay.json" 2>"$tmp/replay.err"
rc=$?
check "keel replay reproduces the state hash with the advisory counts (rc $rc)" test "$rc" -eq 0 -a \
  "$(json_get "$tmp/replay.json" 'd["state_hash"]')" = "$(json_get "$s" 'd["state_hash"]')" -a \
  "$(json_get "$tmp/replay.json" 'd["can"]["remote_bus"]["error_frames"]')" = 4
