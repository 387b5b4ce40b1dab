#!/usr/bin/env bash
# Fault: a console unplugged (issue 16 item 11). `keel run` (50 Hz, DDS on) on a cannelloni
# CAN tunnel with two signed consoles: station 1, a helm console holding the helm with
# 5 deg of rudder, whose frames stop at 3 s (unplugged), and station 2, a weapons console
# that goes on to the end (the bus itself stays up). Asserted: one heartbeat timeout
# (1 s) later station 1 is lost: the console-lost alarm with the lost station, and the
# autohelm takes the helm (holder 254, autohelm alarm), on the master state (DDS) and in
# the master-state frames on the bus (MsCrew, decoded by canmatrix); the kernel keeps its
# deadline; the input log replays to the same hash.
. "$(dirname "${BASH_SOURCE[0]}")/fault_lib.sh"
fault_enter_netns true "$@"
. "$(dirname "${BASH_SOURCE[0]}")/../panels_can/can_lib.sh"
plan 9
T=$FAULT_TMP
fault_config "$T/keel.toml" "[can]" "master_period_ms = 100" "[vehicle.initial]" "depth_m = 50.0" "speed_mps = 5.0" "rpm = 100.0"
"$KEEL_BIN/keel" keygen "$T/keys.toml" --station 1:helm --station 2:weapons >/dev/null || bail "keel keygen"
{
  echo "0 Heartbeat 1 console_kind=helm"
  echo "0 Heartbeat 2 console_kind=weapons"
  echo "50 RoleRequest 1 role=helmsman request=claim"
  for ((t = 100; t <= 3000; t += 100)); do
    echo "$t Heartbeat 1 console_kind=helm roles_held=1"
    echo "$((t + 10)) HelmSurfaces 1 rudder_deg=5 stern_planes_deg=0 fairwater_planes_deg=0"
  done
  for ((t = 100; t <= 9000; t += 100)); do echo "$((t + 50)) Heartbeat 2 console_kind=weapons"; done
} | sort -s -n -k1,1 >"$T/script.txt"
"$KEEL_BIN/keel-cantool" log --key-file "$T/keys.toml" --iface cannelloni <"$T/script.txt" >"$T/frames.log" ||
  bail "keel-cantool log"
pk=$(free_udp_port)
pt=$(free_udp_port)
while [[ $pt == "$pk" ]]; do pt=$(free_udp_port); done
fault_start master "$KEEL_BIN/keel-listen" --topic master_state --timeout 60
fault_start keel "$KEEL_BIN/keel" run --config "$T/keel.toml" --dds --duration 12 --crew-keys "$T/keys.toml" \
  --can "cannelloni:127.0.0.1:$pt:$pk" --log "$T/run.log"
kp=$FAULT_PID
wait_for 30 grep -qs "keel: can on" "$T/keel.err" || bail "keel's CAN bus did not open: $(tail -3 "$T/keel.err")"
wait_for 30 json_lines_match "$T/master.out" '"alarms" in m' || bail "no master state on DDS: $(tail -3 "$T/keel.err")"
"$KEEL_BIN/keel-cantool" play --can "cannelloni:127.0.0.1:$pk:$pt" "$T/frames.log" --record "$T/rec.log" \
  2>"$T/play.err"
check "the consoles played every frame ($(tail -1 "$T/play.err"))" grep -q "sent \([0-9]*\) of \1 frames" "$T/play.err"
wait "$kp"
rc=$?
check "keel run ends normally (rc $rc)" test $rc -eq 0
judge_deadline "$T/keel.out" 600
can_decode "$T/rec.log" >"$T/rec.jsonl"
tap_run $FAULT_PY - "$T/master.out" "$T/rec.jsonl" "$T/keel.out" <<'PY'
import json, sys
ok = lambda c, w: print(("ok - " if c else "not ok - ") + w)
ms = [m for m in (json.loads(l) for l in open(sys.argv[1]) if l.strip()) if "alarms" in m]
held = [m for m in ms if m["holder"][0] == 1]
lost = [m for m in ms if m["alarms"] & 1 and m["alarms"] & 4 and m["holder"][0] == 254 and m["lost_station"] == 1]
ok(held and lost and lost[0]["tick"] > held[-1]["tick"],
   "master state (DDS): station 1 held the helm (%d samples), then console lost (station %s) and the autohelm (%d samples)" %
   (len(held), lost and lost[0]["lost_station"], len(lost)))
fr = [json.loads(l) for l in open(sys.argv[2])]
crew = [f for f in fr if f["name"] == "MsCrew"]
on_bus = [f for f in crew if f["signals"]["alarm_console_lost"] == 1 and f["signals"]["lost_station"] == 1
          and f["signals"]["alarm_autohelm"] == 1]
ok(on_bus and any(f["signals"]["alarm_console_lost"] == 0 for f in crew),
   "the other console sees it on the bus: MsCrew alarm_console_lost, lost_station 1, alarm_autohelm (%d of %d frames)" %
   (len(on_bus), len(crew)))
s = json.loads(open(sys.argv[3]).read().strip().splitlines()[-1])
c = s.get("crew", {})
ok(c.get("stations_lost") == 1 and c.get("holders", {}).get("helmsman") == "autohelm" and "console_lost" in c.get("alarms", []),
   "summary: station lost %s, helm %s, alarms %s" % (c.get("stations_lost"), c.get("holders", {}).get("helmsman"), c.get("alarms")))
PY
judge_replay "$T/run.log" "$T/keel.out"
