#!/usr/bin/env bash
# Keel on real SocketCAN (vcan0) inside a VM (tools/vm/run.sh: Debian's kernel under qemu
# TCG). Console frames built from the DBC and signed with a test key (keel-cantool log) are
# played by canplayer, raw ones sent by cansend; the master state comes back through
# candump and is decoded by canmatrix. Asserts: an authenticated rudder order from the helm
# station turns the boat and appears in the master state; a frame from a station without
# the role, and one with a bad MAC, are refused and counted; unknown ids and short frames
# are counted with their CAN id; a console that goes silent hands the helm to the
# autohelm; a bus-off error frame is detected and the bus recovers; Keel's candump log
# plays back with canplayer and Keel's receive timestamps are the kernel's.
# `make test-vcan` runs it alone.
set -uo pipefail
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
inner=24  # checks printed inside the VM

if [[ -z ${KEEL_IN_VM:-} ]]; then  # --- host side ------------------------------------------
  plan $((1 + inner))
  vmerr=$(mktemp)
  at_exit 'rm -f "$vmerr"'
  tap_run "$root/tools/vm/run.sh" --timeout "${KEEL_VM_TIMEOUT:-240}" --env KEEL_TAP_NESTED=1 "$0" 2>"$vmerr"
  rc=$?
  cat "$vmerr" >&2
  if grep -q '^# keel-vm: guest ready after' "$vmerr" && ((rc != 124 && rc != 125 && rc != 2)); then
    ok "the VM booted and ran the CAN test (exit $rc)"
  else
    nok "the VM booted and ran the CAN test (tools/vm/run.sh exit $rc)"
  fi
  exit "$rc"
fi

# --- inside the VM ---------------------------------------------------------------------------
plan "$inner"
. "$root/tests/panels_can/can_lib.sh"
tmp=$(mktemp -d)
receivers() { grep -c "^ *$1 " /proc/net/can/rcvlist_all 2>/dev/null || true; }
# Starts candump -L on DEV into OUT and waits until its socket is registered; sets dump_pid.
start_candump() {
  local out=$1 dev=$2 before i
  shift 2
  before=$(receivers "$dev")
  candump -L "$@" "$dev" >"$out" 2>&1 &
  dump_pid=$!
  for ((i = 0; i < 200; i++)); do
    (($(receivers "$dev") > before)) && return 0
    sleep 0.05
  done
  return 1
}

cfg=$(can_test_config "$tmp")
"$KEEL_BIN/keel" keygen "$tmp/keys.toml" --station 1:helm-console --station 2:weapons-console >/dev/null
can_frame_script | grep -v ' raw=' >"$tmp/script.txt"  # the raw frames go by cansend below
"$KEEL_BIN/keel-cantool" log --key-file "$tmp/keys.toml" --iface vcan0 <"$tmp/script.txt" >"$tmp/frames.log"
check "keel-cantool log built $(wc -l <"$tmp/frames.log") authenticated frames from the DBC" test -s "$tmp/frames.log"

start_candump "$tmp/dump.log" vcan0 || nok "candump registered on vcan0"
cand_pid=$dump_pid
"$KEEL_BIN/keel" run --config "$cfg" --no-realtime --quiet --duration 11 --crew-keys "$tmp/keys.toml" \
  --can socketcan:vcan0 --can-log "$tmp/keel.log" >"$tmp/summary.json" 2>"$tmp/keel.err" &
keel_pid=$!
for ((i = 0; i < 200; i++)); do
  grep -q "keel: can on" "$tmp/keel.err" 2>/dev/null && break
  kill -0 "$keel_pid" 2>/dev/null || break
  sleep 0.05
done
if ! grep -q "keel: can on socketcan:vcan0" "$tmp/keel.err"; then
  nok "keel run --can socketcan:vcan0 opened the bus: $(tail -3 "$tmp/keel.err")"
  exit 1
fi
ok "keel run --can socketcan:vcan0: $(grep 'keel: can on' "$tmp/keel.err")"

canplayer -I "$tmp/frames.log" &
play_pid=$!
sleep 0.9
cansend vcan0 1A5#0102030405060708                # unknown id in the console range
cansend vcan0 121#00010203                        # HelmSurfaces from station 1, 4 bytes: short
sleep 0.5
cansend vcan0 20000040#0000000000000000           # error frame: bus-off (CAN_ERR_BUSOFF)
wait "$play_pid"
check "canplayer played the authenticated log onto vcan0 (exit 0)" test $? -eq 0
wait "$keel_pid"
rc=$?
sleep 0.2
kill "$cand_pid" 2>/dev/null
wait "$cand_pid" 2>/dev/null
check "keel run exited 0 (rc $rc)" test "$rc" -eq 0
s=$tmp/summary.json
eval "$(json_vars "$s" S ticks='d["ticks"]' iface='d["can"]["bus"]["interface"]' allocs='d["allocs_after_freeze"]' \
  bad_mac='d["rejected"].get("crew.bad_mac", 0)' not_holder='d["rejected"].get("crew.not_holder", 0)' \
  unknown_id='d["rejected"].get("can.unknown_id", 0)' bad_length='d["rejected"].get("can.bad_length", 0)' \
  frames_in='d["can"]["frames_in"]' bus_off_events='d["can"]["bus_off_events"]' port_bus_off='d["can"]["bus"]["bus_off"]' \
  restarts='d["can"]["bus"]["restarts"]' state='d["can"]["bus"]["state"]' helm='d["crew"]["holders"]["helmsman"]')"
if [[ -z $S_ticks ]]; then
  nok "keel run printed its JSON summary: $(tail -5 "$tmp/keel.err")"
  exit 1
fi
check "the bus is vcan0, CAN FD capable ($S_iface)" test "$S_iface" = vcan0
check "allocs_after_freeze = 0 on real SocketCAN ($S_allocs)" test "$S_allocs" = 0
check "crew.bad_mac refused and counted ($S_bad_mac)" test "$S_bad_mac" -ge 1
check "crew.not_holder refused and counted ($S_not_holder)" test "$S_not_holder" -ge 1
check "can.unknown_id refused and counted ($S_unknown_id)" test "$S_unknown_id" -ge 1
check "can.bad_length refused and counted ($S_bad_length)" test "$S_bad_length" -ge 1
check "the refusal events name the CAN ids (0x1a5 unknown, 0x121 short and bad MAC)" \
  bash -c "grep -q 'can.unknown_id.*\[0x1a5\]' '$tmp/keel.err' && grep -q 'can.bad_length.*\[0x121\]' '$tmp/keel.err' && grep -q 'crew.bad_mac.*\[0x121\]' '$tmp/keel.err'"
n_sent=$(($(wc -l <"$tmp/frames.log") + 2))
check "every console frame reached the decoder ($S_frames_in of $n_sent + 1 error frame)" \
  test "$S_frames_in" -eq $((n_sent + 1))
check "bus-off detected from the error frame (events $S_bus_off_events, port $S_port_bus_off)" \
  test "$S_bus_off_events" -ge 1 -a "$S_port_bus_off" -ge 1
check "the bus recovered from bus-off (restarts $S_restarts, state $S_state)" \
  test "$S_restarts" -ge 1 -a "$S_state" = active

can_decode "$tmp/dump.log" >"$tmp/dump.jsonl"
/usr/bin/python3 - "$tmp/dump.jsonl" >"$tmp/verdict.txt" <<'PY'
import json, sys
fr = [json.loads(l) for l in open(sys.argv[1])]
helm = [f for f in fr if f["name"] == "MsHelm"]
nav = [f for f in fr if f["name"] == "MsNav"]
crew = [f for f in fr if f["name"] == "MsCrew"]
ordered = [f for f in helm if f["signals"]["helm_holder"] == 1 and abs(f["signals"]["rudder_deg"] - 20) < 1e-6]
auto = [f for f in helm if f["signals"]["helm_holder"] == 254]
lost = [f for f in crew if f["signals"]["alarm_console_lost"] == 1]
busoff = [f for f in crew if f["signals"]["bus_state"] == 3]
courses = [f["signals"]["course_deg"] for f in nav]
turn = 0.0
if courses:
    d = [(c - courses[0] + 540) % 360 - 180 for c in courses]
    turn = max(d, key=abs)
print(f"master_frames {len(helm) + len(nav) + len(crew)}")
print(f"rudder20_helm1 {len(ordered)}")
print(f"autohelm_after {len(auto)}")
print(f"console_lost {len(lost)}")
print(f"bus_off_shown {len(busoff)}")
print(f"max_turn_deg {turn:.2f}")
PY
get() { awk -v k="$1" '$1 == k {print $2}' "$tmp/verdict.txt"; }
check "candump saw Keel's master-state frames on vcan0 ($(get master_frames) decoded by canmatrix)" test "$(get master_frames)" -gt 50
check "the master state shows station 1 holding the helm with rudder 20 deg ($(get rudder20_helm1) MsHelm frames)" \
  test "$(get rudder20_helm1)" -gt 0
check "the authenticated rudder order turns the boat to starboard (course +$(get max_turn_deg) deg in MsNav)" \
  /usr/bin/python3 -c "import sys; sys.exit(0 if $(get max_turn_deg) >= 1.0 else 1)"
check "the silent helm console handed the helm to the autohelm ($(get autohelm_after) MsHelm frames with holder 254)" \
  test "$(get autohelm_after)" -gt 0
check "the console-lost alarm is raised in MsCrew ($(get console_lost) frames)" test "$(get console_lost)" -gt 0
check "MsCrew showed the bus-off state to the consoles ($(get bus_off_shown) frames)" test "$(get bus_off_shown)" -gt 0
check "summary: helm held by the autohelm at the end" test "$S_helm" = autohelm

# Receive timestamps are the kernel's: Keel's candump log and candump agree on each frame.
/usr/bin/python3 - "$tmp/keel.log" "$tmp/dump.log" >"$tmp/ts.txt" <<'PY'
import sys
def frames(p):
    out = {}
    for l in open(p):
        t, _, f = l.split()[:3]
        out.setdefault(f, []).append(float(t.strip("()")))
    return out
k, c = frames(sys.argv[1]), frames(sys.argv[2])
worst, n = 0.0, 0
for f, ts in k.items():
    if not f.startswith(("11", "12", "13")) or f not in c:  # console frames Keel received
        continue
    for a, b in zip(ts, c[f]):
        worst = max(worst, abs(a - b))
        n += 1
print(n, f"{worst * 1e6:.0f}")
PY
read -r n_ts worst_us <"$tmp/ts.txt"
check "Keel's receive timestamps equal candump's for $n_ts frames (worst difference ${worst_us} us)" \
  test "$n_ts" -gt 50 -a "$worst_us" -le 1000

# Keel's own candump log plays back with canplayer (onto vcan1) and candump sees every frame.
# (candump without -e does not subscribe to error frames: leave those out of the count)
lines=$(grep -vc ' 2[0-9A-F]\{7\}#' "$tmp/keel.log")
start_candump "$tmp/back.log" vcan1 -r 8388608 -n "$lines" || nok "candump registered on vcan1"
back_pid=$dump_pid
canplayer -I "$tmp/keel.log" -t -g 1 vcan1=vcan0 2>"$tmp/canplayer.err"
for ((i = 0; i < 100; i++)); do kill -0 "$back_pid" 2>/dev/null || break; sleep 0.1; done
kill "$back_pid" 2>/dev/null
wait "$back_pid" 2>/dev/null
if [[ $(wc -l <"$tmp/back.log") -eq $lines ]]; then
  ok "canplayer replayed Keel's --can-log ($lines frames) and candump on vcan1 saw every one"
else
  nok "canplayer replayed Keel's --can-log ($lines frames) and candump on vcan1 saw $(wc -l <"$tmp/back.log")"
  echo "# canplayer: $(head -c 300 "$tmp/canplayer.err")"
  ip -s link show vcan1 | sed 's/^/# /'
fi

# candump's capture of the session plays into keel batch: the same refusals.
"$KEEL_BIN/keel" batch --config "$cfg" --quiet --duration 10 --crew-keys "$tmp/keys.toml" \
  --can-replay "$tmp/dump.log" >"$tmp/batch.json" 2>"$tmp/batch.err"
eval "$(json_vars "$tmp/batch.json" B bad_mac='d["rejected"].get("crew.bad_mac", 0)' \
  not_holder='d["rejected"].get("crew.not_holder", 0)' unknown_id='d["rejected"].get("can.unknown_id", 0)' \
  bad_length='d["rejected"].get("can.bad_length", 0)')"
same=0
[[ "$B_bad_mac $B_not_holder $B_unknown_id $B_bad_length" == "$S_bad_mac $S_not_holder $S_unknown_id $S_bad_length" ]] && same=1
check "keel batch --can-replay of candump's capture refuses the same frames" test "$same" -eq 1
((same)) || { head -c 600 "$tmp/batch.err" | sed 's/^/# /'; head -3 "$tmp/dump.log" | sed 's/^/# /'; }
