#!/usr/bin/env bash
# Fault: the cannelloni peer gone and back (issue 16 item 11). `keel run` (50 Hz, DDS on) on
# a cannelloni CAN tunnel; the peer (keel-cantool play: a cannelloni gateway with a signed
# helm console behind it, holding the helm) plays frames to 3.5 s and exits, so its UDP
# port closes; 2.5 s later a new peer
# process on the same port goes on where the first stopped (freshness counters continue)
# and the console claims the helm again. Asserted: while the peer is gone, the console is
# lost (console-lost alarm, autohelm: master state on DDS) and Keel's sends to it are
# never stall the kernel; once it is back the station is alive, holds the helm again and
# the alarm clears; the new peer's sequence restart is not taken for lost frames (it was
# counted as 184 sequence gaps before), no frame is lost on the way in; the kernel keeps its deadline; the input log replays to the same hash.
. "$(dirname "${BASH_SOURCE[0]}")/fault_lib.sh"
fault_enter_netns true "$@"
. "$(dirname "${BASH_SOURCE[0]}")/../panels_can/can_lib.sh"
plan 12
T=$FAULT_TMP
fault_config "$T/keel.toml" "[can]" "master_period_ms = 100" "[vehicle.initial]" "depth_m = 50.0" "speed_mps = 5.0" "rpm = 100.0"
"$KEEL_BIN/keel" keygen "$T/keys.toml" --station 1:helm >/dev/null || bail "keel keygen"
{
  echo "0 Heartbeat 1 console_kind=helm"
  echo "50 RoleRequest 1 role=helmsman request=claim"
  for ((t = 100; t <= 3500; t += 100)); do
    echo "$t Heartbeat 1 console_kind=helm roles_held=1"
    echo "$((t + 10)) HelmSurfaces 1 rudder_deg=5 stern_planes_deg=0 fairwater_planes_deg=0"
  done
  echo "6000 Heartbeat 1 console_kind=helm"
  echo "6050 RoleRequest 1 role=helmsman request=claim"
  for ((t = 6100; t <= 9000; t += 100)); do
    echo "$t Heartbeat 1 console_kind=helm roles_held=1"
    echo "$((t + 10)) HelmSurfaces 1 rudder_deg=-5 stern_planes_deg=0 fairwater_planes_deg=0"
  done
} | sort -s -n -k1,1 >"$T/script.txt"
"$KEEL_BIN/keel-cantool" log --key-file "$T/keys.toml" --iface cannelloni <"$T/script.txt" >"$T/frames.log" ||
  bail "keel-cantool log"
# One log (counters increase throughout), split at the gap: the first peer's and the second's.
awk '{ t = substr($1, 2, length($1) - 2) + 0; print > (t < 1700000005 ? "'"$T"'/a.log" : "'"$T"'/b.log") }' "$T/frames.log"
pk=$(free_udp_port)
pt=$(free_udp_port)
while [[ $pt == "$pk" ]]; do pt=$(free_udp_port); done
fault_start master "$KEEL_BIN/keel-listen" --topic master_state --timeout 60
fault_start keel "$KEEL_BIN/keel" run --config "$T/keel.toml" --dds --duration 14 --crew-keys "$T/keys.toml" \
  --can "cannelloni:127.0.0.1:$pt:$pk" --log "$T/run.log"
kp=$FAULT_PID
wait_for 30 grep -qs "keel: can on" "$T/keel.err" || bail "keel's CAN bus did not open: $(tail -3 "$T/keel.err")"
wait_for 30 json_lines_match "$T/master.out" '"alarms" in m' || bail "no master state on DDS: $(tail -3 "$T/keel.err")"
"$KEEL_BIN/keel-cantool" play --can "cannelloni:127.0.0.1:$pk:$pt" "$T/a.log" 2>"$T/play-a.err"
check "the first peer played its frames, then went ($(tail -1 "$T/play-a.err"))" grep -q "sent \([0-9]*\) of \1 frames" "$T/play-a.err"
check "peer gone: console lost and the autohelm on the master state" \
  wait_for 20 json_lines_match "$T/master.out" 'm["alarms"] & 1 and m["holder"][0] == 254 and m["lost_station"] == 1'
gone=$(wc -l <"$T/master.out")
# The gap: a second of master state (10 samples) with the peer gone, then it comes back.
wait_for 20 lines_at_least "$T/master.out" $((gone + 10))
"$KEEL_BIN/keel-cantool" play --can "cannelloni:127.0.0.1:$pk:$pt" "$T/b.log" 2>"$T/play-b.err"
check "the peer came back on the same port and played its frames ($(tail -1 "$T/play-b.err"))" grep -q "sent \([0-9]*\) of \1 frames" "$T/play-b.err"
wait "$kp"
rc=$?
check "keel run ends normally (rc $rc)" test $rc -eq 0
judge_deadline "$T/keel.out" 700
tap_run $FAULT_PY - "$T/master.out" "$gone" "$T/keel.out" "$(($(wc -l <"$T/a.log") + $(wc -l <"$T/b.log")))" <<'PY'
import json, sys
ok = lambda c, w: print(("ok - " if c else "not ok - ") + w)
ms = [m for m in (json.loads(l) for l in open(sys.argv[1]) if l.strip()) if "alarms" in m]
after = ms[int(sys.argv[2]):]
back = [m for m in after if m["holder"][0] == 1 and not m["alarms"] & 1 and m["stations"][1]["alive"] == 1]
ok(back and abs(back[-1]["controls"][0] + 5) < 1e-9,
   "peer back: station 1 alive, holds the helm again, console-lost alarm clear, its rudder -5 applied (%d samples)" % len(back))
s = json.loads(open(sys.argv[3]).read().strip().splitlines()[-1])
bus = s.get("can", {}).get("bus", {})
print("# can.bus: %s" % json.dumps(bus))
played = int(sys.argv[4])
ok(s.get("can", {}).get("frames_in") == played and bus.get("rx_ring_dropped", 1) == 0 and bus.get("rx_os_dropped", 1) == 0,
   "every frame of both peers reached the decoder (%s of %d), none dropped" % (s.get("can", {}).get("frames_in"), played))
ok(bus.get("rx_seq_gaps") == 0,
   "the new peer's sequence (restarted at 0 after the silence) is no gap: rx_seq_gaps %s (no frame was lost)" % bus.get("rx_seq_gaps"))
# Sends to a closed port are no error for an unconnected UDP socket (Linux reports ICMP
# port-unreachable to connected sockets only): Keel keeps sending, nothing queues up.
ok(bus.get("tx_frames", 0) >= 600 and bus.get("tx_queue_full", 1) == 0 and bus.get("tx_ring_dropped", 1) == 0,
   "Keel kept sending its master state through the gap: %s frames, queue full %s, ring dropped %s, tx errors %s" %
   (bus.get("tx_frames"), bus.get("tx_queue_full"), bus.get("tx_ring_dropped"), bus.get("tx_errors")))
PY
judge_replay "$T/run.log" "$T/keel.out"
