#!/usr/bin/env bash
# The console frames of the VM test, over the cannelloni UDP backend on the loopback (a host
# without kernel CAN): keel run --can cannelloni:..., frames built from the DBC and signed
# with a test key (keel-cantool log), played by keel-cantool play, master state recorded
# and decoded by canmatrix. Asserts: an authenticated rudder order from the helm station
# turns the boat and appears in the master state; a station without the role and a forged
# MAC are refused and counted (with the CAN id); unknown ids and short frames are counted;
# a console that falls silent hands the helm to the autohelm; allocs_after_freeze = 0;
# the input log replays to the same state hash; a candump log replays into keel batch with
# the same decisions; a saturated bus (8,000 frames/s) loses no frame.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 26
. "$here/can_lib.sh"
tmp=$(mktemp -d /tmp/keel-cannelloni.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
[[ -n ${KEEL_KEEP_TMP:-} ]] || at_exit cleanup

cfg=$(can_test_config "$tmp")
"$KEEL_BIN/keel" keygen "$tmp/keys.toml" --station 1:helm-console --station 2:weapons-console >/dev/null || {
  nok "keel keygen"
  exit 1
}
can_frame_script >"$tmp/script.txt"
"$KEEL_BIN/keel-cantool" log --key-file "$tmp/keys.toml" --iface cannelloni <"$tmp/script.txt" >"$tmp/frames.log"
check "keel-cantool log built $(wc -l <"$tmp/frames.log") authenticated frames from the DBC" test -s "$tmp/frames.log"

pk=$(free_udp_port)
pt=$(free_udp_port)
while [[ $pt == "$pk" ]]; do pt=$(free_udp_port); done

# Starts keel run in the background; waits until its CAN bus is open. Sets keel_pid.
start_keel() {  # start_keel SUMMARY ERR [ARGS...]
  local out=$1 err=$2 i
  shift 2
  "$KEEL_BIN/keel" run --config "$cfg" --no-realtime --quiet --crew-keys "$tmp/keys.toml" \
    --can "cannelloni:127.0.0.1:$pt:$pk" "$@" >"$out" 2>"$err" &
  keel_pid=$!
  pids+=("$keel_pid")
  for ((i = 0; i < 200; i++)); do
    grep -q "keel: can on" "$err" 2>/dev/null && return 0
    kill -0 "$keel_pid" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}

if ! start_keel "$tmp/summary.json" "$tmp/keel.err" --duration 10 --can-log "$tmp/keel.log" --log "$tmp/input.log"; then
  nok "keel run --can cannelloni started: $(tail -3 "$tmp/keel.err")"
  exit 1
fi
ok "keel run --can cannelloni:127.0.0.1:$pt:$pk opened its bus"
"$KEEL_BIN/keel-cantool" play --can "cannelloni:127.0.0.1:$pk:$pt" "$tmp/frames.log" --record "$tmp/rec.log" \
  --linger 3.0 2>"$tmp/play.err"
check "keel-cantool play sent every frame ($(tail -1 "$tmp/play.err"))" grep -q "sent \([0-9]*\) of \1 frames" "$tmp/play.err"
wait "$keel_pid"
rc=$?
check "keel run exited 0 (rc $rc)" test "$rc" -eq 0
s=$tmp/summary.json
if ! json_get "$s" 'd["ticks"]' >/dev/null 2>&1; then
  nok "keel run printed its JSON summary: $(tail -5 "$tmp/keel.err")"
  exit 1
fi

check "allocs_after_freeze = 0 with the CAN path attached ($(json_get "$s" 'd["allocs_after_freeze"]'))" \
  test "$(json_get "$s" 'd["allocs_after_freeze"]')" = 0
for r in crew.bad_mac crew.not_holder can.unknown_id can.bad_length; do
  n=$(json_get "$s" "d['rejected'].get('$r', 0)")
  check "$r refused and counted ($n)" test "$n" -ge 1
done
check "the refusal events name the CAN ids (0x1a5 unknown, 0x121 bad MAC)" \
  bash -c "grep -q 'can.unknown_id.*\[0x1a5\]' '$tmp/keel.err' && grep -q 'crew.bad_mac.*\[0x121\]' '$tmp/keel.err'"
check "no frame lost between the tunnel and the kernel (rx_ring_dropped 0, rx_seq_gaps 0)" \
  test "$(json_get "$s" 'd["can"]["bus"]["rx_ring_dropped"] + d["can"]["bus"]["rx_seq_gaps"]')" = 0
check "every frame played reached the decoder ($(json_get "$s" 'd["can"]["frames_in"]') of $(wc -l <"$tmp/frames.log"))" \
  test "$(json_get "$s" 'd["can"]["frames_in"]')" -eq "$(wc -l <"$tmp/frames.log")"

can_decode "$tmp/rec.log" >"$tmp/rec.jsonl"
/usr/bin/python3 - "$tmp/rec.jsonl" >"$tmp/verdict.txt" <<'PY'
import json, sys
fr = [json.loads(l) for l in open(sys.argv[1])]
helm = [f for f in fr if f["name"] == "MsHelm"]
nav = [f for f in fr if f["name"] == "MsNav"]
crew = [f for f in fr if f["name"] == "MsCrew"]
t0 = fr[0]["t"] if fr else 0
ordered = [f for f in helm if f["signals"]["helm_holder"] == 1 and abs(f["signals"]["rudder_deg"] - 20) < 1e-6]
auto = [f for f in helm if f["signals"]["helm_holder"] == 254]
lost = [f for f in crew if f["signals"]["alarm_console_lost"] == 1]
courses = [f["signals"]["course_deg"] for f in nav]
turn = 0.0
if courses:  # signed: rudder +20 (starboard) must turn her to starboard (course increases)
    d = [(c - courses[0] + 540) % 360 - 180 for c in courses]
    turn = max(d, key=abs)
print(f"master_frames {len(fr)}")
print(f"rudder20_helm1 {len(ordered)}")
print(f"autohelm_after {len(auto)} first_at {auto[0]['t'] - t0 if auto else -1:.2f}")
print(f"console_lost {len(lost)}")
print(f"max_turn_deg {turn:.2f}")
PY
get() { awk -v k="$1" '$1 == k {print $2}' "$tmp/verdict.txt"; }
check "master-state frames came back over the tunnel ($(get master_frames), decoded by canmatrix)" test "$(get master_frames)" -gt 50
check "the master state shows station 1 holding the helm with rudder 20 deg ($(get rudder20_helm1) MsHelm frames)" \
  test "$(get rudder20_helm1)" -gt 0
check "the authenticated rudder order turns the boat to starboard (course +$(get max_turn_deg) deg in the master state)" \
  /usr/bin/python3 -c "import sys; sys.exit(0 if $(get max_turn_deg) >= 1.0 else 1)"
check "the silent helm console handed the helm to the autohelm ($(get autohelm_after) MsHelm frames with holder 254)" \
  test "$(get autohelm_after)" -gt 0
check "the console-lost alarm is raised in MsCrew" test "$(get console_lost)" -gt 0
check "summary: helm held by the autohelm at the end" test "$(json_get "$s" 'd["crew"]["holders"]["helmsman"]')" = autohelm

# Keel's own candump log: every frame in and out, readable by candump's tools.
rx=$(grep -c ' 1[0-9A-F][0-9A-F]#' "$tmp/keel.log" || true)
tx=$(grep -c ' 50[0-7]#' "$tmp/keel.log" || true)
check "keel --can-log wrote candump lines for frames in ($rx) and out ($tx)" test "$rx" -gt 0 -a "$tx" -gt 0
check "keel --can-log parses as a candump log (keel-cantool play on an in-process bus)" \
  "$KEEL_BIN/keel-cantool" play --can inproc "$tmp/keel.log"

# Determinism: the input log replays to the same state hash.
"$KEEL_BIN/keel" replay --quiet "$tmp/input.log" >"$tmp/replay.json" 2>"$tmp/replay.err"
rc=$?
check "keel replay of the CAN run reproduces the state hash (rc $rc)" test "$rc" -eq 0 -a \
  "$(json_get "$tmp/replay.json" 'd["state_hash"]')" = "$(json_get "$s" 'd["state_hash"]')"

# The same frames as a candump log played into keel batch (simulated clock): same decisions.
"$KEEL_BIN/keel" batch --config "$cfg" --quiet --duration 10 --crew-keys "$tmp/keys.toml" \
  --can-replay "$tmp/frames.log" >"$tmp/batch.json" 2>"$tmp/batch.err"
same=1
for r in crew.bad_mac crew.not_holder can.unknown_id can.bad_length; do
  [[ $(json_get "$tmp/batch.json" "d['rejected'].get('$r', 0)") == $(json_get "$s" "d['rejected'].get('$r', 0)") ]] || same=0
done
check "keel batch --can-replay of the same log refuses the same frames" test "$same" -eq 1
check "keel batch --can-replay: the silent console's helm goes to the autohelm" \
  test "$(json_get "$tmp/batch.json" 'd["crew"]["holders"]["helmsman"]')" = autohelm

# A saturated 1 Mbit/s bus: ~8,000 frames/s for 2 s, nothing lost, nothing allocated.
/usr/bin/python3 - >"$tmp/sat.txt" <<'PY'
print("0 Heartbeat 1 console_kind=helm")
print("1 RoleRequest 1 role=helmsman request=claim")
n = 16000
for i in range(n):
    t = 10 + i * 2000.0 / n
    if i % 800 == 0:
        print(f"{t:.3f} Heartbeat 1 console_kind=helm")
    else:
        print(f"{t:.3f} HelmSurfaces 1 rudder_deg={(i % 400) / 10 - 20:.1f}")
PY
"$KEEL_BIN/keel-cantool" log --key-file "$tmp/keys.toml" --iface cannelloni <"$tmp/sat.txt" >"$tmp/sat.log"
if start_keel "$tmp/sat.json" "$tmp/sat.err" --duration 4; then
  "$KEEL_BIN/keel-cantool" play --can "cannelloni:127.0.0.1:$pk:$pt" "$tmp/sat.log" 2>"$tmp/satplay.err"
  wait "$keel_pid"
  n=$(wc -l <"$tmp/sat.log")
  got=$(json_get "$tmp/sat.json" 'd["can"]["frames_in"]')
  check "saturated bus: $got of $n frames reached the decoder, none dropped" test "$got" -eq "$n"
  check "saturated bus: the OS dropped no datagram ($(json_get "$tmp/sat.json" 'd["can"]["bus"]["rx_os_dropped"]'))" \
    test "$(json_get "$tmp/sat.json" 'd["can"]["bus"]["rx_os_dropped"]')" = 0
  check "saturated bus: allocs_after_freeze = 0, refusals $(json_get "$tmp/sat.json" 'sum(d["rejected"].values())')" \
    test "$(json_get "$tmp/sat.json" 'd["allocs_after_freeze"]')" = 0 -a \
    "$(json_get "$tmp/sat.json" 'sum(d["rejected"].values())')" = 0
  echo "# saturated bus: coalesced $(json_get "$tmp/sat.json" 'd["can"]["frames_coalesced"]') frames, overruns $(json_get "$tmp/sat.json" 'd["overruns"]'), max tick $(json_get "$tmp/sat.json" 'd["max_tick_us"]') us (timing: see make bench)"
else
  nok "keel run for the saturation run started: $(tail -3 "$tmp/sat.err")"
fi
