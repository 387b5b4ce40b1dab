#!/usr/bin/env bash
# Fault: DIS send errors (issue 16 item 11). In a private network namespace the route to
# Keel's DIS destination (127.0.0.2, loopback) is made unreachable (ip rule ... unreachable:
# sendto fails with EHOSTUNREACH at once; no packet leaves the namespace), while Keel sends
# an Entity State every 0.2 s. Asserted while it runs: every failed datagram is counted
# (dis.transport.tx_errors), the send thread never stalls the kernel (no ring drop, all
# ticks on time), the DIS send alarm is raised (master state ALARM_DIS_SEND_FAILED on DDS,
# an ALARM line on stderr). Then the route comes back in mid-run: datagrams reach a
# receiver on 127.0.0.2 again and the alarm clears. The input log replays to the same hash.
# (A closed port on a reachable host is no error for an unconnected UDP socket: Linux
# reports ICMP port-unreachable only to connected ones, so the route is what fails here.)
. "$(dirname "${BASH_SOURCE[0]}")/fault_lib.sh"
fault_enter_netns 'ip rule add pref 10 to 127.0.0.2/32 unreachable && ip rule add pref 100 lookup local && ip rule del pref 0' "$@"
plan 11
T=$FAULT_TMP
port=$($FAULT_PY -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
fault_config "$T/keel.toml" "[dis]" "enabled = true" "address = \"127.0.0.2:$port\"" "heartbeat_s = 0.2"
# A receiver on the destination: counts what arrives, from when the route is back.
$FAULT_PY - "$port" "$T/rx.txt" <<'PY' &
import socket, sys, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.bind(("127.0.0.2", int(sys.argv[1])))
s.settimeout(0.5)
n, end = 0, time.time() + 40
while time.time() < end:
    try:
        d = s.recv(9000)
    except socket.timeout:
        continue
    if len(d) >= 12 and d[2] == 1:  # PDU type 1: Entity State
        n += 1
        open(sys.argv[2], "w").write("%d\n" % n)
PY
FAULT_PIDS+=($!)
fault_start master "$KEEL_BIN/keel-listen" --topic master_state --timeout 40
fault_start keel "$KEEL_BIN/keel" run --config "$T/keel.toml" --dds --duration 14 --log "$T/run.log"
kp=$FAULT_PID
wait_for 30 json_lines_match "$T/master.out" 'm["alarms"] & 128' ||
  bail "no master state with ALARM_DIS_SEND_FAILED within 30 s: $(tail -3 "$T/keel.err")"
check "while the route is unreachable keel still runs (the send thread does not stall it)" kill -0 "$kp"
# The ALARM line comes from the main thread's status poll (every 200 ms), not with the
# master state sample: wait for it, as for the sample.
alarm_re="ALARM: DIS send failed \((Network is unreachable|No route to host)\)"
wait_for 10 grep -Eq "$alarm_re" "$T/keel.err"
check "stderr says ALARM: DIS send failed (errno named) while running" grep -Eq "$alarm_re" "$T/keel.err"
grep -m1 "ALARM" "$T/keel.err" | sed 's/^/# /'
check "nothing reached the destination while unreachable" test ! -e "$T/rx.txt"
# Two more seconds of failed sends (20 master state samples at 10 Hz), then the route comes back.
n0=$(wc -l <"$T/master.out")
wait_for 20 lines_at_least "$T/master.out" $((n0 + 20))
ip rule del pref 10
mark=$(wc -l <"$T/master.out")
wait_for 20 test -s "$T/rx.txt"
check "once the route is back, Entity State PDUs reach the destination ($(cat "$T/rx.txt" 2>/dev/null || echo 0))" test -s "$T/rx.txt"
wait "$kp"
rc=$?
check "keel run ends normally (rc $rc)" test $rc -eq 0
judge_deadline "$T/keel.out" 700
kill "${FAULT_PIDS[@]:0:2}" 2>/dev/null
tap_run $FAULT_PY - "$T/keel.out" "$T/master.out" "$mark" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
ok = lambda c, w: print(("ok - " if c else "not ok - ") + w)
tr = s.get("dis", {}).get("transport", {})
ok(tr.get("tx_errors", 0) >= 10 and tr.get("tx_ring_drops", 1) == 0 and tr.get("tx_datagrams", 0) >= 1,
   "every failed datagram counted, none lost in the ring: tx_errors %s, tx_ring_drops %s, sent %s after the route came back"
   % (tr.get("tx_errors"), tr.get("tx_ring_drops"), tr.get("tx_datagrams")))
ms = [m for m in (json.loads(l) for l in open(sys.argv[2]) if l.strip()) if "alarms" in m]
post = ms[int(sys.argv[3]):]
ok(bool(post) and not post[-1]["alarms"] & 128,
   "master state: ALARM_DIS_SEND_FAILED clears once datagrams go out again (%d samples after the route came back)" % len(post))
PY
judge_replay "$T/run.log" "$T/keel.out"
